#include "fingering/dem/insertion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fingering/core/error.hpp"

namespace fingering::dem {

double layer_count_estimate(const LayerSpec& spec, const ContainerGeometry& g) {
  // E[r^3] for r uniform in R (1 +- s): R^3 (1 + s^2).
  const double r3 = spec.radius * spec.radius * spec.radius * (1.0 + spec.spread * spec.spread);
  const double v = 4.0 / 3.0 * std::numbers::pi * r3;
  return spec.layer_height * g.width * g.depth * spec.packing_fraction / v;
}

std::size_t layer_count(const LayerSpec& spec, const ContainerGeometry& g) {
  return static_cast<std::size_t>(std::llround(layer_count_estimate(spec, g)));
}

std::size_t pour_layer(ParticleState& s,
                       const LayerSpec& spec,
                       const ContainerGeometry& g,
                       double z_start,
                       std::mt19937_64& rng) {
  const std::size_t count = layer_count(spec, g);
  if (count == 0) return 0;
  const double rmax = spec.radius * (1.0 + spec.spread);
  const double pitch = 2.3 * rmax;
  const double jitter = 0.5 * (pitch - 2.0 * rmax) * 0.9;
  // Lattice sites keep a gap to the walls (none across a periodic x).
  const double xlo = g.periodic_x ? g.x0 + 0.5 * pitch : g.x0 + rmax + jitter;
  const double xhi = g.periodic_x ? g.x0 + g.width - 0.5 * pitch : g.x0 + g.width - rmax - jitter;
  const double ylo = g.y0 + rmax + jitter, yhi = g.y0 + g.depth - rmax - jitter;
  const auto nx = static_cast<std::size_t>(std::floor((xhi - xlo) / pitch)) + 1;
  const auto ny = static_cast<std::size_t>(std::max(0.0, std::floor((yhi - ylo) / pitch))) + 1;
  if (xhi < xlo || yhi < ylo)
    throw InputError("container: too narrow for particles of diameter " + std::to_string(2 * rmax) +
                     " m");
  const double sx = nx > 1 ? (xhi - xlo) / static_cast<double>(nx - 1) : 0.0;
  const double sy = ny > 1 ? (yhi - ylo) / static_cast<double>(ny - 1) : 0.0;
  std::int64_t next_id = 1;
  for (std::int64_t v : s.id) next_id = std::max(next_id, v + 1);
  const double z_first = z_start + rmax + jitter;
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t layer = k / (nx * ny);
    const std::size_t in = k % (nx * ny);
    const std::size_t iy = in / nx, ix = in % nx;
    const double cx = xlo + sx * static_cast<double>(ix);
    const double cy = ny > 1 ? ylo + sy * static_cast<double>(iy) : 0.5 * (ylo + yhi);
    const double cz = z_first + pitch * static_cast<double>(layer);
    const double px = cx + jitter * (2.0 * uniform01(rng) - 1.0);
    const double py = cy + jitter * (2.0 * uniform01(rng) - 1.0);
    const double pz = cz + jitter * (2.0 * uniform01(rng) - 1.0);
    const double r = spec.radius * (1.0 + spec.spread * (2.0 * uniform01(rng) - 1.0));
    const double m = spec.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    s.push(next_id++, spec.species, px, py, pz, r, m);
  }
  return count;
}

}  // namespace fingering::dem
