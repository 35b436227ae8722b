#pragma once
// Constructed particle beds for the coarse-graining tests (ground truth we know exactly).
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "fingering/particles/snapshot.hpp"

namespace fingering::coarsegrain::test {

using particles::Box;
using particles::Contacts;
using particles::Snapshot;

inline double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

inline void add_particle(Snapshot& s,
                         int type,
                         const Eigen::Vector3d& r,
                         double radius,
                         double mass,
                         const Eigen::Vector3d& v = Eigen::Vector3d::Zero()) {
  s.id.push_back(static_cast<std::int64_t>(s.id.size()) + 1);
  s.type.push_back(type);
  s.position_m.push_back(r);
  s.radius_m.push_back(radius);
  s.mass_kg.push_back(mass);
  s.velocity_m_per_s.push_back(v);
}

/// Simple cubic packing of touching spheres of diameter d (phi = pi/6) filling
/// [0, nx d] x [0, ny d] x [0, nz d]; particle (ix, iy, iz) has id 1 + ix + nx (iy + ny iz).
inline Snapshot simple_cubic(int nx, int ny, int nz, double d, double rho_p) {
  Snapshot s;
  s.source = "simple_cubic";
  s.box.lo = Eigen::Vector3d::Zero();
  s.box.hi = Eigen::Vector3d(nx * d, ny * d, nz * d);
  const double m = rho_p * sphere_volume(d / 2);
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix)
        add_particle(
            s, 1, Eigen::Vector3d((ix + 0.5) * d, (iy + 0.5) * d, (iz + 0.5) * d), d / 2, m);
  return s;
}

inline std::int64_t sc_id(int nx, int ny, int ix, int iy, int iz) {
  return 1 + ix + nx * (iy + ny * iz);
}

/// Non-overlapping random placement (random sequential addition) of two species in a periodic
/// box; returns the snapshot. Known total solid fraction: sum V_i / box volume. Overlaps are
/// checked against the 27 neighbouring cells of a grid of cells at least one large diameter wide.
inline Snapshot random_periodic(
    const Box& box, int n1, double r1, int n2, double r2, double rho_p, unsigned seed) {
  Snapshot s;
  s.source = "random_periodic";
  s.box = box;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d L = box.size();
  const double reach = 2.0 * std::max(r1, r2);
  std::array<int, 3> nc{};
  for (int a = 0; a < 3; ++a) nc[a] = std::max(1, static_cast<int>(L[a] / reach));
  std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(nc[0] * nc[1] * nc[2]));
  auto cell_of = [&](const Eigen::Vector3d& p, int a) {
    return std::min(nc[a] - 1, static_cast<int>((p[a] - box.lo[a]) / L[a] * nc[a]));
  };
  auto wrap = [&](int i, int a) { return ((i % nc[a]) + nc[a]) % nc[a]; };
  auto place = [&](int count, double r, int type) {
    for (int placed = 0; placed < count;) {
      const Eigen::Vector3d p(
          box.lo[0] + u(rng) * L[0], box.lo[1] + u(rng) * L[1], box.lo[2] + u(rng) * L[2]);
      const int cx = cell_of(p, 0), cy = cell_of(p, 1), cz = cell_of(p, 2);
      bool ok = true;
      for (int dz = -1; dz <= 1 && ok; ++dz)
        for (int dy = -1; dy <= 1 && ok; ++dy)
          for (int dx = -1; dx <= 1 && ok; ++dx) {
            const auto& cell = cells[static_cast<std::size_t>(
                wrap(cx + dx, 0) + nc[0] * (wrap(cy + dy, 1) + nc[1] * wrap(cz + dz, 2)))];
            for (std::size_t j : cell) {
              Eigen::Vector3d dlt = s.position_m[j] - p;
              for (int a = 0; a < 3; ++a) dlt[a] -= L[a] * std::round(dlt[a] / L[a]);
              if (dlt.norm() < r + s.radius_m[j]) {
                ok = false;
                break;
              }
            }
          }
      if (!ok) continue;
      cells[static_cast<std::size_t>(cx + nc[0] * (cy + nc[1] * cz))].push_back(s.size());
      add_particle(s, type, p, r, rho_p * sphere_volume(r));
      ++placed;
    }
  };
  place(n2, r2, 2);  // large ones first: they are the hard ones to fit
  place(n1, r1, 1);
  return s;
}

}  // namespace fingering::coarsegrain::test
