#include "fingering/dem/state.hpp"

#include <array>

namespace fingering::dem {
namespace {

template <class T>
void permute_one(std::vector<T>& v, const std::vector<std::uint32_t>& from) {
  std::vector<T> out(v.size());
  for (std::size_t a = 0; a < from.size(); ++a) out[a] = v[from[a]];
  v.swap(out);
}

// Every per-particle double array, listed once: resize and permute must cover the same set (a
// field that permute missed would silently belong to another particle after a sort).
std::array<std::vector<double>*, 19> double_arrays(ParticleState& s) {
  return {&s.x,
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

void ParticleState::resize(std::size_t n) {
  id.resize(n);
  species.resize(n);
  for (std::vector<double>* v : double_arrays(*this)) v->resize(n, 0.0);
}

void ParticleState::push(
    std::int64_t pid, std::uint8_t sp, double px, double py, double pz, double r, double m) {
  const std::size_t n = size();
  resize(n + 1);
  id[n] = pid;
  species[n] = sp;
  x[n] = px;
  y[n] = py;
  z[n] = pz;
  radius[n] = r;
  mass[n] = m;
  inv_mass[n] = 1.0 / m;
  inv_inertia[n] = 1.0 / (0.4 * m * r * r);
}

void ParticleState::update_derived() {
  for (std::size_t i = 0; i < size(); ++i) {
    inv_mass[i] = 1.0 / mass[i];
    inv_inertia[i] = 1.0 / (0.4 * mass[i] * radius[i] * radius[i]);
  }
}

void ParticleState::permute(const std::vector<std::uint32_t>& from) {
  permute_one(id, from);
  permute_one(species, from);
  for (std::vector<double>* v : double_arrays(*this)) permute_one(*v, from);
}

}  // namespace fingering::dem
