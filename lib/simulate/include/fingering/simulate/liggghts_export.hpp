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
// The time step is the run's (choose_dt: dt_s, or with dt_s = 0 the same automatic step), refused
// above the stability limit unless `unstable_dt`; `hard_particles yes` when a Young's modulus
// exceeds LIGGGHTS' 1e9 Pa guard; the gas is not exported (the deck says so; the caller tells the
// user). The files are staged in a hidden folder beside DIR and moved into place at the end, so
// a failed write leaves no partial deck.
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
                     const std::string& force_name = "force",
                     bool unstable_dt = false,
                     const std::string& unstable_dt_name = "unstable_dt");

}  // namespace fingering::simulate
