#pragma once
// Test helpers for the dump custom reader: a known ground truth (Truth), the dump text that
// holds it (dump_text) and the check that a snapshot read back matches it (expect_matches).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "fingering/particles/dump_custom.hpp"

namespace fingering::particles::dump_truth {

struct Truth {
  std::int64_t step = 1000;
  Box box;
  std::vector<std::int64_t> id;
  std::vector<int> type;
  std::vector<Eigen::Vector3d> x, v, f, w;
  std::vector<double> r, m;
};

inline Truth make_truth(std::size_t n, unsigned seed) {
  Truth t;
  t.box.lo = {-0.001, 0.0, -0.002};
  t.box.hi = {0.041, 0.006, 0.045};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    t.id.push_back(static_cast<std::int64_t>(3 * i + 7));  // not 1..N, not sorted below
    t.type.push_back(u(rng) < 0.5 ? 1 : 2);
    Eigen::Vector3d x;
    for (int a = 0; a < 3; ++a) x[a] = t.box.lo[a] + u(rng) * (t.box.hi[a] - t.box.lo[a]);
    t.x.push_back(x);
    t.v.push_back(Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 0.1);
    t.f.push_back(Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 1e-4);
    t.w.push_back(Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 10.0);
    const double r = 0.0005 + 0.0005 * u(rng);
    t.r.push_back(r);
    t.m.push_back((t.type.back() == 1 ? 2500.0 : 6000.0) * 4.0 / 3.0 * std::numbers::pi * r * r *
                  r);
  }
  // Shuffle the order, as LIGGGHTS writes atoms in memory order.
  std::vector<std::size_t> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = i;
  std::shuffle(p.begin(), p.end(), rng);
  Truth s = t;
  for (std::size_t i = 0; i < n; ++i) {
    s.id[i] = t.id[p[i]];
    s.type[i] = t.type[p[i]];
    s.x[i] = t.x[p[i]];
    s.v[i] = t.v[p[i]];
    s.f[i] = t.f[p[i]];
    s.w[i] = t.w[p[i]];
    s.r[i] = t.r[p[i]];
    s.m[i] = t.m[p[i]];
  }
  return s;
}

inline std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// Value of a named column for atom i.
inline std::string value(const Truth& t, std::size_t i, const std::string& c) {
  const double vol = 4.0 / 3.0 * std::numbers::pi * t.r[i] * t.r[i] * t.r[i];
  if (c == "id") return std::to_string(t.id[i]);
  if (c == "type") return std::to_string(t.type[i]);
  for (int a = 0; a < 3; ++a) {
    const std::string ax(1, "xyz"[a]);
    if (c == ax || c == ax + "u") return num(t.x[i][a]);
    if (c == ax + "s" || c == ax + "su")
      return num((t.x[i][a] - t.box.lo[a]) / (t.box.hi[a] - t.box.lo[a]));
    if (c == "v" + ax) return num(t.v[i][a]);
    if (c == "f" + ax) return num(t.f[i][a]);
    if (c == "omega" + ax) return num(t.w[i][a]);
  }
  if (c == "radius") return num(t.r[i]);
  if (c == "diameter") return num(2.0 * t.r[i]);
  if (c == "mass") return num(t.m[i]);
  if (c == "density") return num(t.m[i] / vol);
  return "42";  // unknown columns: some number
}

inline std::string dump_text(const Truth& t,
                             const std::vector<std::string>& cols,
                             const std::string& flags = "pp pp ff",
                             const std::string& prefix = "") {
  std::ostringstream o;
  o << prefix << "ITEM: TIMESTEP\n"
    << t.step << "\nITEM: NUMBER OF ATOMS\n"
    << t.id.size() << "\nITEM: BOX BOUNDS " << flags << "\n";
  for (int a = 0; a < 3; ++a) o << num(t.box.lo[a]) << " " << num(t.box.hi[a]) << "\n";
  o << "ITEM: ATOMS";
  for (const auto& c : cols) o << " " << c;
  o << " \n";
  for (std::size_t i = 0; i < t.id.size(); ++i) {
    for (const auto& c : cols) o << value(t, i, c) << " ";
    o << "\n";
  }
  return o.str();
}

// Options (GCC 12 warns about designated initializers that leave members out).
inline DumpCustomOptions dt(double timestep_s) {
  DumpCustomOptions o;
  o.timestep_s = timestep_s;
  return o;
}
inline DumpCustomOptions with_units(const UnitScale& u) {
  DumpCustomOptions o;
  o.units = u;
  return o;
}
inline UnitScale length_unit(double m) {
  UnitScale u;
  u.length_m = m;
  return u;
}

inline const std::vector<std::string> kAll = {"id",
                                              "type",
                                              "x",
                                              "y",
                                              "z",
                                              "vx",
                                              "vy",
                                              "vz",
                                              "fx",
                                              "fy",
                                              "fz",
                                              "radius",
                                              "mass",
                                              "omegax",
                                              "omegay",
                                              "omegaz"};

inline void expect_matches(const Snapshot& s, const Truth& t, double tol = 0.0) {
  ASSERT_EQ(s.size(), t.id.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(s.id[i], t.id[i]);
    if (s.has_type()) {
      EXPECT_EQ(s.type[i], t.type[i]);
    }
    EXPECT_LE((s.position_m[i] - t.x[i]).norm(), tol) << i;
    if (s.has_velocity()) {
      EXPECT_LE((s.velocity_m_per_s[i] - t.v[i]).norm(), tol) << i;
    }
    if (s.has_force()) {
      EXPECT_LE((s.force_n[i] - t.f[i]).norm(), tol) << i;
    }
    if (s.has_omega()) {
      EXPECT_LE((s.omega_rad_per_s[i] - t.w[i]).norm(), tol) << i;
    }
    if (s.has_radius()) {
      EXPECT_EQ(s.radius_m[i], t.r[i]) << i;
    }
    if (s.has_mass()) {
      EXPECT_EQ(s.mass_kg[i], t.m[i]) << i;
    }
  }
}

}  // namespace fingering::particles::dump_truth
