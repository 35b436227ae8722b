#pragma once
// The engine's settings keys (core/settings.hpp), declared once beside the structs they set: the
// threads, gravity and neighbour skin (top-level keys), the container and its vibration
// (container.*, vibration.*), and the contact of particles with particles (contact.*) and with
// the walls (wall.*). The run's config (lib/simulate) holds them as its sections, the step bench
// reads them alone; engine_params() makes the engine's parameters of them. A contact-model key
// is added here, carried by engine_params() and read where the pair constants are made
// (Engine's constructor, contact_law.cpp).
#include <cstdint>
#include <limits>
#include <vector>

#include "fingering/core/settings.hpp"
#include "fingering/dem/contact_law.hpp"
#include "fingering/dem/engine.hpp"
#include "fingering/dem/walls.hpp"

namespace fingering::dem {

// Bounds of the keys that pass as numbers but blow a run up within its first steps (issue 23 #3,
// #12: gravity 1e10, an amplitude of 1e300, a container at x0 = 1e300 whose walls coincide in
// double), generous for any bed: centrifuges reach ~1000 g; the paper shakes by 1-3 mm; a
// container a kilometre from the origin still resolves positions to 1e-13 m.
inline constexpr double kMaxGravity = 1e4;    ///< m/s^2
inline constexpr double kMaxAmplitude = 1.0;  ///< m
inline constexpr double kMaxOffset = 1e3;     ///< m, |x0|, |y0|, |z0| of the container

/// How the engine runs: threads, gravity, the neighbour-list skin and the spatial sorting
/// (top-level keys).
struct EngineSettings {
  std::int64_t threads = 1;
  double gravity_m_per_s2 = 9.81;
  double skin_m = 2e-4;
  /// EngineParams::sort_interval. Off by default for now: sorting changes the order in which
  /// contact forces are summed, so every result changes in its last bits (and a chaotic bed's
  /// details beyond them).
  std::int64_t sort_interval_steps = 0;
};

/// One contact's material and dissipation (Hertz-Mindlin with the Coulomb limit and cdt
/// rolling friction; contact_law.hpp).
struct ContactSettings {
  double youngs_modulus_pa = 5e6;
  double poisson_ratio = 0.2;
  double restitution = 0.3;
  double friction = 0.3;
  double rolling_friction = 0.0;  ///< 0: off
  Material material() const { return Material{youngs_modulus_pa, poisson_ratio}; }
};
/// Particle-particle contact (keys contact.*). limit_force applies to the walls too, as one
/// engine-wide switch (EngineParams::limit_force).
struct ParticleContact : ContactSettings {
  bool limit_force = false;  ///< LIGGGHTS' limitForce: the normal force clipped at 0
};
/// Particle-wall contact (keys wall.*).
struct WallContact : ContactSettings {};

/// The container at rest: its box, vibration off (the pouring and settling before a run).
inline ContainerGeometry at_rest(ContainerGeometry g) {
  g.amplitude = 0.0;
  g.frequency = 0.0;
  g.ramp = 0.0;
  return g;
}

/// A species of the engine: its atom type and density (all share the particles' contact).
struct SpeciesType {
  int type = 1;
  double density_kg_per_m3 = 2500.0;
};

/// The engine's parameters of its settings: the container as given (vibrating), species in
/// order (index = ParticleState::species) with the material of `contact`, and the time step.
EngineParams engine_params(const EngineSettings& engine,
                           const ContainerGeometry& container,
                           const ParticleContact& contact,
                           const WallContact& wall,
                           const std::vector<SpeciesType>& species,
                           double dt);

template <class F>
void for_each_field(EngineSettings& e, F&& f) {
  using core::FieldInfo;
  using core::FieldRef;
  constexpr double inf = std::numeric_limits<double>::infinity();
  f(
      FieldInfo{
          "threads", "1", "OpenMP threads (results are bit-identical for the same count)", 1, 1024},
      FieldRef{&e.threads});
  f(FieldInfo{"gravity_m_per_s2",
              "m/s^2",
              "gravitational acceleration (magnitude, along -z)",
              0,
              kMaxGravity},
    FieldRef{&e.gravity_m_per_s2});
  f(FieldInfo{"skin_m", "m", "neighbour-list skin", 0, inf, true}, FieldRef{&e.skin_m});
  f(FieldInfo{"sort_interval_steps",
              "steps",
              "reorder particles by neighbour cell at the first list rebuild on or after every "
              "this many steps (LIGGGHTS atom_modify sort), 0: off",
              0,
              1e15},
    FieldRef{&e.sort_interval_steps});
}

template <class F>
void for_each_field(ContainerGeometry& g, F&& f) {
  using core::FieldInfo;
  using core::FieldRef;
  constexpr double inf = std::numeric_limits<double>::infinity();
  f(FieldInfo{"container.width_m", "m", "inner size along x", 0, inf, true}, FieldRef{&g.width});
  f(FieldInfo{"container.depth_m", "m", "inner size along y (front to back)", 0, inf, true},
    FieldRef{&g.depth});
  f(
      FieldInfo{
          "container.height_m", "m", "inner height (lid position when lid = true)", 0, inf, true},
      FieldRef{&g.height});
  f(FieldInfo{"container.x0_m",
              "m",
              "x of the left wall (with --initial: the file's box unless set)",
              -kMaxOffset,
              kMaxOffset},
    FieldRef{&g.x0});
  f(FieldInfo{"container.y0_m", "m", "y of the front wall", -kMaxOffset, kMaxOffset},
    FieldRef{&g.y0});
  f(FieldInfo{"container.z0_m", "m", "z of the bottom at rest", -kMaxOffset, kMaxOffset},
    FieldRef{&g.z0});
  f(FieldInfo{"container.periodic_x", "bool", "periodic along x (no side walls)"},
    FieldRef{&g.periodic_x});
  f(FieldInfo{"container.lid", "bool", "a lid at z0 + height"}, FieldRef{&g.lid});
  f(FieldInfo{"vibration.amplitude_m",
              "m",
              "container motion z(t) = A sin(2 pi f t)",
              0,
              kMaxAmplitude},
    FieldRef{&g.amplitude});
  f(FieldInfo{"vibration.frequency_hz", "Hz", "vibration frequency f", 0, inf},
    FieldRef{&g.frequency});
  f(FieldInfo{"vibration.ramp_s",
              "s",
              "amplitude grows linearly from 0 over this time (0: full amplitude at t = 0)",
              0,
              inf},
    FieldRef{&g.ramp});
}

template <class F>
void for_each_field(ParticleContact& c, F&& f) {
  using core::FieldInfo;
  using core::FieldRef;
  constexpr double inf = std::numeric_limits<double>::infinity();
  f(FieldInfo{"contact.youngs_modulus_pa", "Pa", "Young's modulus of the particles", 0, inf, true},
    FieldRef{&c.youngs_modulus_pa});
  f(FieldInfo{"contact.poisson_ratio", "1", "Poisson ratio of the particles", -1, 0.5, true},
    FieldRef{&c.poisson_ratio});
  f(
      FieldInfo{
          "contact.restitution", "1", "particle-particle coefficient of restitution", 0, 1, true},
      FieldRef{&c.restitution});
  f(FieldInfo{"contact.friction", "1", "particle-particle Coulomb friction mu_p", 0, inf},
    FieldRef{&c.friction});
  f(FieldInfo{"contact.rolling_friction",
              "1",
              "particle-particle rolling friction (LIGGGHTS cdt), 0: off",
              0,
              inf},
    FieldRef{&c.rolling_friction});
  f(
      FieldInfo{
          "contact.limit_force",
          "bool",
          "clip the normal force at 0, particles and walls (LIGGGHTS limitForce; off as there)"},
      FieldRef{&c.limit_force});
}

template <class F>
void for_each_field(WallContact& c, F&& f) {
  using core::FieldInfo;
  using core::FieldRef;
  constexpr double inf = std::numeric_limits<double>::infinity();
  f(FieldInfo{"wall.youngs_modulus_pa", "Pa", "Young's modulus of the walls", 0, inf, true},
    FieldRef{&c.youngs_modulus_pa});
  f(FieldInfo{"wall.poisson_ratio", "1", "Poisson ratio of the walls", -1, 0.5, true},
    FieldRef{&c.poisson_ratio});
  f(FieldInfo{"wall.restitution", "1", "particle-wall coefficient of restitution", 0, 1, true},
    FieldRef{&c.restitution});
  f(FieldInfo{"wall.friction", "1", "particle-wall Coulomb friction", 0, inf},
    FieldRef{&c.friction});
  f(FieldInfo{"wall.rolling_friction", "1", "particle-wall rolling friction (cdt), 0: off", 0, inf},
    FieldRef{&c.rolling_friction});
}

}  // namespace fingering::dem
