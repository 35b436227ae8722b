// Engine::save / restore: the engine's complete hot state, so that a restored engine continues
// bit for bit (nothing that influences later steps is recomputed). The layout is the body of a
// run checkpoint (lib/simulate checkpoint.hpp): u64 particle count, i64 step, the particle
// arrays, then the neighbour lists with their contact springs.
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
}

void Engine::restore(ByteReader& r) {
  const std::string& where = r.where;
  const auto n = r.pod<std::uint64_t>();
  set_step(r.pod<std::int64_t>());
  r.vec(s_.id);
  r.vec(s_.species);
  for (auto* v : particle_arrays(s_)) {
    r.vec(*v);
    if (v->size() != n) throw InputError(where + ": checkpoint arrays differ in length");
  }
  if (s_.id.size() != n || s_.species.size() != n)
    throw InputError(where + ": checkpoint arrays differ in length");
  for (std::uint8_t sp : s_.species)
    if (sp >= params_.species.size())
      throw InputError(where + ": checkpoint names an unknown species");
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
  const bool ok = l.pair_offset.size() == n + 1 && l.wall_offset.size() == n + 1 &&
                  l.pair_offset.back() == l.pair_j.size() &&
                  l.pair_shear.size() == 3 * l.pair_j.size() &&
                  l.wall_offset.back() == l.wall_id.size() &&
                  l.wall_shear.size() == 3 * l.wall_id.size() && l.ref_x.size() == n;
  if (!ok) throw InputError(where + ": checkpoint lists are inconsistent");
  for (std::uint32_t j : l.pair_j)
    if (j >= n) throw InputError(where + ": checkpoint lists are inconsistent");
  for (std::uint8_t wall : l.wall_id)
    if (wall >= kWallCount) throw InputError(where + ": checkpoint lists are inconsistent");
}

}  // namespace fingering::dem
