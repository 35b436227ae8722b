#pragma once
// Neighbour lists: a cell list (cells >= the largest cut-off) builds a half Verlet list of
// particle pairs (j > i, stored per i in ascending j) within R_i + R_j + skin, and a list of
// the walls each particle is within R_i + skin of. The lists stay valid until a particle has
// moved more than skin/2 relative to the container (which moves rigidly along z) since the last
// build (Engine::step checks it). Each list slot carries its contact's tangential spring (3
// doubles); a rebuild carries the springs of pairs that stay in the list over to their new slots
// (merge of the two sorted per-particle lists), so history survives rebuilds exactly.
//
// Spatial sorting (LIGGGHTS' atom_modify sort): a build with sort = true first reorders the
// particles by cell (the cell grid's z-major order, particles of a cell in their previous order:
// a stable counting sort, so the order is a function of the state alone). Every array of the
// ParticleState is permuted, and the previous lists with their springs are renumbered before the
// carry-over: a pair whose two particles swap order (j < i after the sort) is stored under the
// other particle and its spring negated (the spring is i's tangential displacement relative to
// j). Particles that are near in space are then near in memory, which the contact loop's reads
// of j and the threads' force buffers (j - i is small) profit from.
//
// No allocation in steady state: vectors keep their capacity between builds (a sort allocates).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fingering/dem/state.hpp"
#include "fingering/dem/walls.hpp"

namespace fingering::dem {

class NeighborList {
 public:
  /// Builds the lists (wrapping x into the container first when periodic), carrying history
  /// over from the previous build. t: current time (wall positions).
  /// threads: OpenMP threads for the scans (1: serial). sort: reorder the particles by cell
  /// first (above); `moved_from` then holds the permutation (new index a was moved_from[a]).
  void build(ParticleState& s,
             const Container& c,
             double t,
             double skin,
             int threads = 1,
             bool sort = false);

  // Pair list (CSR over particles).
  std::vector<std::size_t> pair_offset;  ///< N + 1
  std::vector<std::uint32_t> pair_j;
  std::vector<double> pair_shear;  ///< 3 per pair
  // Wall list (CSR over particles).
  std::vector<std::size_t> wall_offset;  ///< N + 1
  std::vector<std::uint8_t> wall_id;
  std::vector<double> wall_shear;  ///< 3 per entry
  // Positions and container offset at the last build.
  std::vector<double> ref_x, ref_y, ref_z;
  double ref_offset = 0.0;
  std::int64_t builds = 0;
  /// The last sorting build's permutation (empty before one, or after builds without sort).
  std::vector<std::uint32_t> moved_from;

  std::size_t pairs() const { return pair_j.size(); }
  /// Bytes held (capacity) by the lists and the cell grid.
  std::size_t bytes() const;

 private:
  void bin(const ParticleState& s, const Container& c, double cell);
  /// Sorts s by the cells of bin() (then the identity order of the grid) and renumbers the
  /// previous lists (their springs negated where a pair's order swaps).
  void sort_by_cell(ParticleState& s, bool have_old);
  template <bool Fill>
  void scan(const ParticleState& s, const Container& c, double t, double skin, int threads);

  // Cell grid.
  double cell_ = 0.0;
  double lo_[3] = {0, 0, 0};
  int n_[3] = {1, 1, 1};
  std::vector<std::uint32_t> cell_start_, cell_items_, cell_of_;
  std::vector<std::uint32_t> pair_count_, wall_count_;
  // Previous lists for the carry-over.
  std::vector<std::size_t> old_pair_offset_, old_wall_offset_;
  std::vector<std::uint32_t> old_pair_j_;
  std::vector<std::uint8_t> old_wall_id_;
  std::vector<double> old_pair_shear_, old_wall_shear_;
};

}  // namespace fingering::dem
