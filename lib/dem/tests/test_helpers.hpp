#pragma once
// Small builders shared by the dem tests: an engine in a large empty box (no gravity) for
// collision tests, and poured beds.
#include <cmath>
#include <numbers>

#include "fingering/dem/engine.hpp"

namespace fingering::dem::testing {

inline double sphere_mass(double r, double rho) {
  return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

/// Parameters for one species (type 1) of the paper's heavy beads, walls of the same material,
/// no gravity, a 0.1 m box with no vibration.
inline EngineParams free_space_params(double restitution, double friction, double dt) {
  EngineParams p;
  p.container.width = 0.1;
  p.container.depth = 0.1;
  p.container.height = 0.1;
  p.container.lid = true;
  Material m{5e6, 0.2};
  p.species = {SpeciesInfo{1, 6000.0, m}};
  p.wall_material = m;
  p.restitution = p.wall_restitution = restitution;
  p.friction = p.wall_friction = friction;
  p.gravity = 0.0;
  p.dt = dt;
  p.skin = 2e-4;
  p.threads = 1;
  return p;
}

}  // namespace fingering::dem::testing
