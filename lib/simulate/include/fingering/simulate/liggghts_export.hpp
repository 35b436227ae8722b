#pragma once
// --export-liggghts DIR: the same set-up as a LIGGGHTS-PUBLIC 3.8 deck (Debian's `liggghts`),
// for runs too large for one machine:
//   DIR/in.fingering     the input script (run: liggghts -in in.fingering -screen /dev/null,
//                        or mpirun -np P liggghts -in in.fingering)
//   DIR/wall_*.stl       planar mesh walls (two triangles each; mesh walls can move)
//   DIR/data.particles   the initial particles (only with --initial), read by read_data
// Contact model `hertz tangential history` (+ `rolling_friction cdt` when set), the walls as
// atom type 3 with their own material, the container vibrated by `fix move/mesh ... wiggle`,
// dumps in the layout `fingering dumps` reads: dump.<step>.txt (dump custom), pair.<step>.local
// (compute pair/gran/local pos id force) and wall.<step>.local (wall/gran/local, default).
// Poured layers use fix insert/pack with three discrete radii per species (-spread, 0,
// +spread; number fractions 1/4, 1/2, 1/4) since particletemplate/sphere takes one radius.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "fingering/simulate/config.hpp"

namespace fingering::simulate {

void export_liggghts(Config c,
                     const std::filesystem::path& dir,
                     const std::optional<std::filesystem::path>& initial,
                     bool force,
                     std::int64_t initial_snapshot = 0,
                     const std::string& what = "export_dir",
                     const std::string& force_name = "force");

}  // namespace fingering::simulate
