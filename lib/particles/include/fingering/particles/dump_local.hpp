#pragma once
// Reader for LIGGGHTS `dump local` files of `compute pair/gran/local` (particle-particle contacts)
// and `compute wall/gran/local` (particle-wall contacts). Such a dump names its columns only
// c_ID[1] ... c_ID[N], so what each column holds follows from the keywords given to the compute.
// LIGGGHTS 3.8 (src/compute_pair_gran_local.cpp) writes the groups in this fixed order, whatever
// the order of the keywords:
//
//   pos(6) vel(6) id(3) force(3) force_normal(3) force_tangential(3) torque(3)
//   torque_normal(3) torque_tangential(3) history(H) contactArea(1) delta(1) contactPoint(3)
//   ms_id(2) heatFlux(1, always the last column)
//
// With no keywords the compute writes pos vel id force torque history contactArea (H = 3 for
// `tangential history`: 25 columns). Pair rows: pos = centres of i and j, vel = velocities of i
// and j, id = (id_i, id_j, 1 if across a periodic boundary), force = force on i exerted by j.
// Wall rows: pos = (contact point, particle centre), vel = (wall, particle), id = (mesh index in
// fix wall/gran, triangle, particle id), force = force on the particle; LIGGGHTS 3.8 leaves the
// contactPoint columns of wall rows unset, so the contact point comes from `pos`.
//
// Columns are located by their index k in c_ID[k], so a dump of a subset of the columns (or with
// columns of other computes mixed in) is read correctly. Rows change order between steps; match
// them to particles by id (checks.hpp: match_contacts).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fingering/particles/dump_custom.hpp"
#include "fingering/particles/snapshot.hpp"

namespace fingering::particles {

enum class ContactKind { kPair, kWall };

/// Where each group starts among the compute's columns (0-based: group column k is c_ID[k+1]);
/// -1 where the group is absent.
struct ContactLayout {
  ContactKind kind = ContactKind::kPair;
  int history_values = 3;
  int pos = -1, vel = -1, id = -1, force = -1, force_normal = -1, force_tangential = -1;
  int torque = -1, torque_normal = -1, torque_tangential = -1, history = -1;
  int contact_area = -1, delta = -1, contact_point = -1, ms_id = -1, heat_flux = -1;
  int columns = 0;  ///< total number of columns the compute produces

  /// Layout for the keywords of `compute pair/gran/local` or `wall/gran/local` (separated by
  /// spaces or commas, any order, e.g. "pos id force"); empty = the compute's defaults.
  /// `history_values` is the number of history values of the contact model (3 for Hertz with
  /// tangential history). Throws InputError naming an unknown keyword.
  static ContactLayout from_keywords(std::string_view keywords,
                                     ContactKind kind = ContactKind::kPair,
                                     int history_values = 3);
  /// "pos c1-6, id c7-9, force c10-12" (1-based like c_ID[k]).
  std::string describe() const;
};

struct DumpLocalOptions {
  ContactLayout layout = ContactLayout::from_keywords("");
  UnitScale units;
  /// Bytes read per block.
  std::size_t block_bytes = std::size_t{1} << 22;
};

/// Streams the contact blocks of one dump local file. Each Contacts gets id_i, id_j (kWallId for
/// wall rows), force_on_i_n, and where the layout has them: position_i_m / position_j_m,
/// contact_point_m (wall rows), periodic flags (pair rows) and wall_mesh_id (wall rows).
/// Errors (InputError, "file:line: ..."): a layout without id or force, a column count that does
/// not fit the layout, truncated blocks, count mismatches, non-numeric tokens, NaN/inf,
/// non-integral ids, and ids that "%g" printing has rounded (>= 1e6 in exponent form).
class DumpLocalReader {
 public:
  explicit DumpLocalReader(const std::filesystem::path& path, DumpLocalOptions options = {});
  ~DumpLocalReader();
  DumpLocalReader(DumpLocalReader&&) noexcept;
  DumpLocalReader& operator=(DumpLocalReader&&) noexcept;

  bool next(Contacts& out);
  std::optional<Contacts> next();
  std::size_t count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

std::vector<Contacts> read_dump_local(const std::filesystem::path& path,
                                      const DumpLocalOptions& options = {});

}  // namespace fingering::particles
