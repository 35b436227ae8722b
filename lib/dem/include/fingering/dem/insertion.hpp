#pragma once
// Insertion: a layer of particles poured into the container. The particles are placed on a
// loose jittered lattice (spacing 1.15 x the largest diameter, solid fraction ~ 0.3) above
// `z_start`, at rest, with radii uniform in r (1 +- spread); their number is the settled layer
// volume x packing fraction / mean particle volume. Deterministic from the seed (a 64-bit
// Mersenne twister with the toolkit's own uniform mapping, so any standard library gives the
// same numbers).
#include <cstdint>
#include <random>

#include "fingering/dem/state.hpp"
#include "fingering/dem/walls.hpp"

namespace fingering::dem {

struct LayerSpec {
  std::uint8_t species = 0;
  double radius = 0.85e-3;  ///< mean radius, m
  double spread = 0.1;
  double density = 2500.0;
  double layer_height = 0.01;  ///< settled height, m
  double packing_fraction = 0.6;
};

/// Particles in a settled layer of the spec over the container's floor, in double and unrounded
/// (finite for any finite sizes: what a memory check wants before anything is counted).
double layer_count_estimate(const LayerSpec& spec, const ContainerGeometry& g);
/// The same, rounded: the number pour_layer places.
std::size_t layer_count(const LayerSpec& spec, const ContainerGeometry& g);

/// Appends the layer's particles (ids continue from the largest present). z_start: lowest
/// allowed particle bottom. Returns the number appended.
std::size_t pour_layer(ParticleState& s,
                       const LayerSpec& spec,
                       const ContainerGeometry& g,
                       double z_start,
                       std::mt19937_64& rng);

/// Uniform double in [0, 1) from the top 53 bits.
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

}  // namespace fingering::dem
