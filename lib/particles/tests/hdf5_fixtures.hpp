#pragma once
// Test helpers for the HDF5 snapshot files: snapshots and contacts with every field filled from
// a seed, and exact comparisons of what a round trip gives back.
#include <gtest/gtest.h>

#include <random>

#include "fingering/particles/snapshot.hpp"

namespace fingering::particles::hdf5_fixtures {

inline Snapshot make_snapshot(std::size_t n, unsigned seed, bool full) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Snapshot s;
  s.step = 12345 + seed;
  s.time_s = 0.12345 + seed;
  s.time_known = true;
  s.box.lo = {-0.001, 0.0, -0.002};
  s.box.hi = {0.041, 0.006, 0.045};
  s.box.periodic = {false, true, false};
  s.source = "made-up:" + std::to_string(seed);
  for (std::size_t i = 0; i < n; ++i) {
    s.id.push_back(static_cast<std::int64_t>(1000 + 2 * i));
    s.position_m.emplace_back(u(rng), u(rng), u(rng));
    if (full) {
      s.type.push_back(1 + static_cast<int>(i % 2));
      s.velocity_m_per_s.emplace_back(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
      s.radius_m.push_back(0.0005 + 1e-4 * u(rng));
      s.mass_kg.push_back(1e-6 * (1.0 + u(rng)));
      s.density_kg_per_m3.push_back(2500.0 + u(rng));
      s.force_n.emplace_back(u(rng), u(rng), u(rng));
      s.omega_rad_per_s.emplace_back(u(rng), u(rng), u(rng));
    }
  }
  return s;
}

inline Contacts make_contacts(const Snapshot& s, std::size_t m, unsigned seed, bool wall) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Contacts c;
  c.step = s.step;
  c.source = "made-up contacts";
  for (std::size_t k = 0; k < m; ++k) {
    c.id_i.push_back(s.id[rng() % s.size()]);
    c.id_j.push_back(wall ? Contacts::kWallId : s.id[rng() % s.size()]);
    c.force_on_i_n.emplace_back(u(rng), u(rng), u(rng));
    c.position_i_m.emplace_back(u(rng), u(rng), u(rng));
    if (wall) {
      c.contact_point_m.emplace_back(u(rng), u(rng), 0.0);
      c.wall_mesh_id.push_back(static_cast<int>(rng() % 3));
    } else {
      c.position_j_m.emplace_back(u(rng), u(rng), u(rng));
      c.periodic.push_back(static_cast<std::uint8_t>(rng() % 2));
    }
  }
  return c;
}

inline void expect_equal(const Snapshot& a, const Snapshot& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.time_s, b.time_s);
  EXPECT_EQ(a.time_known, b.time_known);
  EXPECT_EQ(a.box.lo, b.box.lo);
  EXPECT_EQ(a.box.hi, b.box.hi);
  EXPECT_EQ(a.box.periodic, b.box.periodic);
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.type, b.type);
  EXPECT_EQ(a.position_m, b.position_m);
  EXPECT_EQ(a.velocity_m_per_s, b.velocity_m_per_s);
  EXPECT_EQ(a.radius_m, b.radius_m);
  EXPECT_EQ(a.mass_kg, b.mass_kg);
  EXPECT_EQ(a.density_kg_per_m3, b.density_kg_per_m3);
  EXPECT_EQ(a.force_n, b.force_n);
  EXPECT_EQ(a.omega_rad_per_s, b.omega_rad_per_s);
}

inline void expect_equal(const Contacts& a, const Contacts& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.id_i, b.id_i);
  EXPECT_EQ(a.id_j, b.id_j);
  EXPECT_EQ(a.force_on_i_n, b.force_on_i_n);
  EXPECT_EQ(a.contact_point_m, b.contact_point_m);
  EXPECT_EQ(a.position_i_m, b.position_i_m);
  EXPECT_EQ(a.position_j_m, b.position_j_m);
  EXPECT_EQ(a.periodic, b.periodic);
  EXPECT_EQ(a.wall_mesh_id, b.wall_mesh_id);
}

}  // namespace fingering::particles::hdf5_fixtures
