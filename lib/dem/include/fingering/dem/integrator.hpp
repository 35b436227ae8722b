#pragma once
// Velocity Verlet for translation and rotation (as LIGGGHTS fix nve/sphere):
//   first half:  v += dt/2 F/m,  w += dt/2 T/I,  x += dt v
//   (forces at the new positions, with the half-step velocities)
//   second half: v += dt/2 F/m,  w += dt/2 T/I
// with I = 2/5 m r^2. The force arrays hold the total force including gravity. Per particle,
// so that the engine can fuse them with its other per-particle loops (one parallel region
// less per step).
#include <cstddef>

#include "fingering/dem/state.hpp"

namespace fingering::dem {

inline void verlet_first_half(ParticleState& s, std::size_t i, double dt) {
  const double h = 0.5 * dt;
  const double a = h * s.inv_mass[i];
  s.vx[i] += a * s.fx[i];
  s.vy[i] += a * s.fy[i];
  s.vz[i] += a * s.fz[i];
  s.x[i] += dt * s.vx[i];
  s.y[i] += dt * s.vy[i];
  s.z[i] += dt * s.vz[i];
  const double b = h * s.inv_inertia[i];
  s.wx[i] += b * s.tx[i];
  s.wy[i] += b * s.ty[i];
  s.wz[i] += b * s.tz[i];
}

inline void verlet_second_half(ParticleState& s, std::size_t i, double dt) {
  const double h = 0.5 * dt;
  const double a = h * s.inv_mass[i];
  s.vx[i] += a * s.fx[i];
  s.vy[i] += a * s.fy[i];
  s.vz[i] += a * s.fz[i];
  const double b = h * s.inv_inertia[i];
  s.wx[i] += b * s.tx[i];
  s.wy[i] += b * s.ty[i];
  s.wz[i] += b * s.tz[i];
}

}  // namespace fingering::dem
