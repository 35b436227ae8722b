#pragma once
// The engine's hot state: one structure of arrays, one entry per particle, SI units.
// Converted to particles::Snapshot only at output (engine.hpp). The index order changes only
// when the neighbour list sorts the particles by cell (NeighborList::build with sort, at a
// rebuild, which remaps the lists and their contact history with them); the engine keeps each
// index's place in the order it was given (Engine::input_index) and writes its outputs in that.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace fingering::dem {

struct ParticleState {
  std::vector<std::int64_t> id;
  std::vector<std::uint8_t> species;  ///< index into the species table (0-based)
  std::vector<double> x, y, z;        ///< position, m
  std::vector<double> vx, vy, vz;     ///< velocity, m/s
  std::vector<double> wx, wy, wz;     ///< angular velocity, rad/s
  std::vector<double> fx, fy, fz;     ///< total force (contacts + gravity), N
  std::vector<double> tx, ty, tz;     ///< total torque, N m
  std::vector<double> radius;         ///< m
  std::vector<double> mass;           ///< kg
  std::vector<double> inv_mass;       ///< 1/kg
  std::vector<double> inv_inertia;    ///< 1/(kg m^2), solid sphere I = 2/5 m r^2

  std::size_t size() const { return id.size(); }
  void resize(std::size_t n);
  /// Appends one particle at rest (derived arrays filled from radius and mass).
  void push(std::int64_t pid, std::uint8_t sp, double px, double py, double pz, double r, double m);
  /// Recomputes inv_mass and inv_inertia from mass and radius.
  void update_derived();
  /// Reorders every array: new index a holds what index from[a] held (from: a permutation).
  void permute(const std::vector<std::uint32_t>& from);
};

}  // namespace fingering::dem
