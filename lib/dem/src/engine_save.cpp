// Engine::save / restore: the engine's complete hot state, so that a restored engine continues
// bit for bit (nothing that influences later steps is recomputed). The layout is the body of a
// run checkpoint (lib/simulate checkpoint.hpp): u64 particle count, i64 step, the particle
// arrays (in the engine's own order), then the neighbour lists with their contact springs, then
// each index's input place and the step of the next spatial sort (version 4 of the checkpoint).
#include <algorithm>
#include <cmath>
#include <numeric>

#include "fingering/core/error.hpp"
#include "fingering/dem/bytes.hpp"
#include "fingering/dem/engine.hpp"

namespace fingering::dem {
namespace {

// The per-particle arrays after id and species, in the order they are saved.
template <class State>
auto particle_arrays(State& s) {
  return std::array{&s.x,
                    &s.y,
                    &s.z,
                    &s.vx,
                    &s.vy,
                    &s.vz,
                    &s.wx,
                    &s.wy,
                    &s.wz,
                    &s.fx,
                    &s.fy,
                    &s.fz,
                    &s.tx,
                    &s.ty,
                    &s.tz,
                    &s.radius,
                    &s.mass,
                    &s.inv_mass,
                    &s.inv_inertia};
}

}  // namespace

void Engine::save(ByteWriter& w) const {
  w.pod(static_cast<std::uint64_t>(s_.size()));
  w.pod(step_);
  w.vec(s_.id);
  w.vec(s_.species);
  for (const auto* v : particle_arrays(s_)) w.vec(*v);
  w.vec(lists_.pair_offset);
  w.vec(lists_.pair_j);
  w.vec(lists_.pair_shear);
  w.vec(lists_.wall_offset);
  w.vec(lists_.wall_id);
  w.vec(lists_.wall_shear);
  w.vec(lists_.ref_x);
  w.vec(lists_.ref_y);
  w.vec(lists_.ref_z);
  w.pod(lists_.ref_offset);
  w.pod(lists_.builds);
  w.vec(input_index_);
  w.pod(next_sort_);
}

// A checkpoint is input: its checksum only proves it was not damaged, not that its writer was
// this program (anyone can recompute it). Everything the loops index with is checked here, so
// that a crafted file is an InputError and never an out-of-range read, a loop that does not end
// (a decreasing offset is a huge unsigned count) or a particle without mass.
void Engine::restore(ByteReader& r, bool with_order) {
  const std::string& where = r.where;
  const auto bad = [&where](const char* what) {
    return InputError(where + ": checkpoint " + what);
  };
  const auto n = r.pod<std::uint64_t>();
  const auto step = r.pod<std::int64_t>();
  if (step < 0) throw bad("has a negative step count");
  set_step(step);
  r.vec(s_.id);
  r.vec(s_.species);
  for (auto* v : particle_arrays(s_)) {
    r.vec(*v);
    if (v->size() != n) throw bad("arrays differ in length");
    for (double x : *v)
      if (!std::isfinite(x)) throw bad("holds a value that is NaN or inf");
  }
  if (s_.id.size() != n || s_.species.size() != n) throw bad("arrays differ in length");
  for (std::uint8_t sp : s_.species)
    if (sp >= params_.species.size()) throw bad("names an unknown species");
  for (std::size_t i = 0; i < n; ++i)
    if (!(s_.radius[i] > 0.0 && s_.mass[i] > 0.0 && s_.inv_mass[i] > 0.0 &&
          s_.inv_inertia[i] > 0.0))
      throw bad("holds a particle without a positive radius and mass");
  {
    std::vector<std::int64_t> ids = s_.id;
    std::sort(ids.begin(), ids.end());
    if (!ids.empty() && ids.front() < 0) throw bad("holds a negative particle id");
    if (std::adjacent_find(ids.begin(), ids.end()) != ids.end())
      throw bad("holds a particle id twice");
  }
  NeighborList& l = lists_;
  r.vec(l.pair_offset);
  r.vec(l.pair_j);
  r.vec(l.pair_shear);
  r.vec(l.wall_offset);
  r.vec(l.wall_id);
  r.vec(l.wall_shear);
  r.vec(l.ref_x);
  r.vec(l.ref_y);
  r.vec(l.ref_z);
  l.ref_offset = r.pod<double>();
  l.builds = r.pod<std::int64_t>();
  const bool sizes_ok =
      l.pair_offset.size() == n + 1 && l.wall_offset.size() == n + 1 &&
      l.pair_offset.back() == l.pair_j.size() && l.pair_shear.size() == 3 * l.pair_j.size() &&
      l.wall_offset.back() == l.wall_id.size() && l.wall_shear.size() == 3 * l.wall_id.size() &&
      l.ref_x.size() == n && l.ref_y.size() == n && l.ref_z.size() == n;
  if (!sizes_ok || l.pair_offset[0] != 0 || l.wall_offset[0] != 0)
    throw bad("lists are inconsistent");
  // Row i of each list: offsets that never decrease, and the rows' entries as build() makes
  // them - partners j > i in increasing order (each pair once), walls of this container in
  // increasing order.
  bool present[kWallCount] = {};
  for (int w : box_.walls()) present[w] = true;
  // First every offset (never decreasing from 0 to the size bounds them all), then the rows.
  for (std::size_t i = 0; i < n; ++i)
    if (l.pair_offset[i + 1] < l.pair_offset[i] || l.wall_offset[i + 1] < l.wall_offset[i])
      throw bad("lists are inconsistent (an offset decreases)");
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t last = i;
    for (std::size_t k = l.pair_offset[i]; k < l.pair_offset[i + 1]; ++k) {
      if (l.pair_j[k] <= last || l.pair_j[k] >= n)
        throw bad("lists are inconsistent (a contact partner out of order or range)");
      last = l.pair_j[k];
    }
    int last_wall = -1;
    for (std::size_t k = l.wall_offset[i]; k < l.wall_offset[i + 1]; ++k) {
      const int w = l.wall_id[k];
      if (w <= last_wall || w >= kWallCount || !present[w])
        throw bad("lists are inconsistent (a wall out of order or not of this container)");
      last_wall = w;
    }
  }
  for (const auto* v : {&l.pair_shear, &l.wall_shear, &l.ref_x, &l.ref_y, &l.ref_z})
    for (double x : *v)
      if (!std::isfinite(x)) throw bad("holds a value that is NaN or inf");
  if (!std::isfinite(l.ref_offset) || l.builds < 0) throw bad("lists are inconsistent");
  if (with_order) {
    r.vec(input_index_);
    next_sort_ = r.pod<std::int64_t>();
    if (input_index_.size() != n) throw bad("arrays differ in length");
    std::vector<std::uint8_t> seen(n, 0);
    for (std::uint32_t k : input_index_) {
      if (k >= n || seen[k] != 0) throw bad("holds an input order that is not a permutation");
      seen[k] = 1;
    }
    if (next_sort_ < 0) throw bad("holds a negative step of the next sort");
  } else {
    input_index_.resize(n);
    std::iota(input_index_.begin(), input_index_.end(), std::uint32_t{0});
    next_sort_ = 0;
  }
}

}  // namespace fingering::dem
