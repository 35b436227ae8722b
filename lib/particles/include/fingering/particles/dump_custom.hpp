#pragma once
// Reader for LAMMPS/LIGGGHTS text `dump custom` files: one or many snapshots per file, each
//
//   ITEM: TIMESTEP / <step> / ITEM: NUMBER OF ATOMS / <N> / ITEM: BOX BOUNDS pp pp ff /
//   <xlo xhi> / <ylo yhi> / <zlo zhi> / ITEM: ATOMS <names...> / N lines of values
//
// (optionally preceded by ITEM: UNITS and ITEM: TIME, which LAMMPS writes with dump_modify
// units/time yes). Columns may come in any order; they are matched by the names in the ITEM: ATOMS
// line. Recognised names (others are skipped, unparsed):
//   id type | x y z, xu yu zu (unwrapped), xs ys zs or xsu ysu zsu (scaled by the box) |
//   vx vy vz | fx fy fz | omegax omegay omegaz | radius or diameter | mass or density | time
// id and a position for each axis are required; a vector quantity needs all three components.
// With density and radius but no mass, mass = density * 4/3 pi r^3. Orthogonal boxes only: a
// triclinic header (xy xz yz) is rejected with a message.
//
// Units: LIGGGHTS runs with "units si", so values are taken as SI unless a UnitScale says how
// large the dump's length, mass and time units are (unit_style() gives the scale of each LAMMPS
// `units` style with a fixed size in SI). A dump that names its units (ITEM: UNITS, written by
// dump_modify units yes) must agree with the scale: another style is an InputError.
//
// Streaming: the reader holds one block of the file (4 MiB) and one snapshot; next() parses the
// next snapshot with std::from_chars. Every error is an InputError naming "file:line" and what
// was expected (truncated snapshot, count mismatch, wrong number of columns, a non-numeric
// token, NaN or inf, a non-positive radius or mass, duplicate ids).
//
// **Example**:
//   DumpCustomOptions options;
//   options.timestep_s = 1e-5;
//   DumpCustomReader reader("dump.vibrated.txt", options);
//   Snapshot s;
//   while (reader.next(s)) { require_columns(s, {"vx", "vy", "vz"}, "velocity profile"); ... }
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fingering/particles/snapshot.hpp"

namespace fingering::particles {

/// Size of the dump's units in SI. Identity for LIGGGHTS ("units si"); for LAMMPS "units cgs"
/// use length_m = 1e-2, mass_kg = 1e-3, time_s = 1. Derived units follow: velocity
/// L/T, force M L/T^2, angular velocity 1/T, density M/L^3.
struct UnitScale {
  double length_m = 1.0;
  double mass_kg = 1.0;
  double time_s = 1.0;
  /// The LAMMPS style these numbers are ("cgs"), empty when they were given as numbers: then
  /// an ITEM: UNITS other than "si" is accepted only with a non-identity scale.
  std::string style;
  bool is_identity() const { return length_m == 1.0 && mass_kg == 1.0 && time_s == 1.0; }
};

/// The LAMMPS `units` styles with a fixed size in SI (LAMMPS' units doc): si, cgs (cm, g, s),
/// real (Angstrom, g/mol, fs), metal (Angstrom, g/mol, ps), electron (Bohr, amu, fs), micro
/// (um, pg, us), nano (nm, ag, ns). g/mol is one atom's mass, 1e-3 kg / N_A.
const std::vector<std::string>& unit_styles();

/// The scale of a style in unit_styles(); InputError naming `what` otherwise: `lj` (reduced
/// units, whose size is the simulation's own sigma, m and epsilon) with that reason, anything
/// else with the list of styles.
UnitScale unit_style(std::string_view name, std::string_view what);

struct DumpCustomOptions {
  /// DEM time step, s: time_s = step * timestep_s when the dump has no time of its own
  /// (ITEM: TIME or a "time" column win over it). 0 = unknown (Snapshot::time_known = false).
  double timestep_s = 0.0;
  UnitScale units;
  /// Reject a snapshot in which an id occurs twice (costs one pass over the ids).
  bool check_unique_ids = true;
  /// Bytes read per block.
  std::size_t block_bytes = std::size_t{1} << 22;
};

class DumpCustomReader {
 public:
  /// Opens the file (InputError if it cannot be opened or the options are invalid).
  explicit DumpCustomReader(const std::filesystem::path& path, DumpCustomOptions options = {});
  ~DumpCustomReader();
  DumpCustomReader(DumpCustomReader&&) noexcept;
  DumpCustomReader& operator=(DumpCustomReader&&) noexcept;

  /// Parses the next snapshot into `out` (reusing its memory); false at the end of the file.
  bool next(Snapshot& out);
  std::optional<Snapshot> next();
  /// Snapshots returned so far.
  std::size_t count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// All snapshots of one file (convenience for small files and tests).
std::vector<Snapshot> read_dump_custom(const std::filesystem::path& path,
                                       const DumpCustomOptions& options = {});

}  // namespace fingering::particles
