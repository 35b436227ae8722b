// Density, solid fraction, velocity and kinetic stress on constructed beds with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "fingering/coarsegrain/coarse_grain.hpp"
#include "fingering/core/error.hpp"
#include "fingering/testing/input_error.hpp"
#include "test_util.hpp"

namespace fingering::coarsegrain {
namespace {

using test::add_particle;
using test::sphere_volume;

const KernelType kAll[] = {KernelType::kHeaviside, KernelType::kGaussian, KernelType::kLucy};

std::string kname(const ::testing::TestParamInfo<KernelType>& info) {
  return std::string(to_string(info.param));
}

class FieldsByKernel : public ::testing::TestWithParam<KernelType> {};

/// Random particles whose kernels lie well inside the grid along every grid axis.
particles::Snapshot random_cloud(int n, unsigned seed) {
  particles::Snapshot s;
  s.source = "cloud";
  s.box.lo = Eigen::Vector3d(0, 0, 0);
  s.box.hi = Eigen::Vector3d(20e-3, 10e-3, 30e-3);
  std::mt19937 rng(seed);
  // The widest kernel below reaches 4.5 mm: it stays inside the box.
  std::uniform_real_distribution<double> x(6e-3, 14e-3), y(4.6e-3, 5.4e-3), z(6e-3, 24e-3),
      m(1e-6, 3e-6);
  for (int i = 0; i < n; ++i)
    add_particle(s, 1 + i % 2, Eigen::Vector3d(x(rng), y(rng), z(rng)), 0.5e-3, m(rng));
  return s;
}

TEST_P(FieldsByKernel, MassIsConservedOnEveryGrid) {
  const particles::Snapshot s = random_cloud(300, 3);
  double total = 0.0;
  for (double m : s.mass_kg) total += m;
  for (const char* axes : {"o", "z", "xz", "xyz"}) {
    Options o;
    o.kernel = GetParam();
    o.width_m = 1.5e-3;
    o.grid.axes = parse_axes(axes, "test");
    o.grid.spacing_m = {0.25e-3, 0.25e-3, 0.25e-3};
    const Fields f = coarse_grain(s, nullptr, o);
    const double mass = f.density_kg_per_m3.sum() * f.grid.cell_volume_m3();
    // Point sampling converges like the spacing where a kernel jumps (Heaviside; the cut Gaussian
    // in 3D), like its square where the kernel is smooth.
    const double tol = GetParam() == KernelType::kHeaviside  ? 2e-3
                       : GetParam() == KernelType::kGaussian ? 3e-5
                                                             : 3e-6;
    EXPECT_NEAR(mass / total, 1.0, tol) << axes;
    // Solid volume likewise.
    double volume = 0.0;
    for (double r : s.radius_m) volume += sphere_volume(r);
    EXPECT_NEAR(f.solid_fraction.sum() * f.grid.cell_volume_m3() / volume, 1.0, tol) << axes;
    // Species add up.
    EXPECT_TRUE(
        ((f.solid_fraction_by_type.at(1) + f.solid_fraction_by_type.at(2)) - f.solid_fraction)
            .abs()
            .maxCoeff() <= 1e-12 * f.solid_fraction.maxCoeff());
  }
}

TEST_P(FieldsByKernel, SimpleCubicPackingHasPiOverSixInTheInterior) {
  const double d = 1e-3;
  const particles::Snapshot s = test::simple_cubic(16, 16, 16, d, 2500.0);
  Options o;
  o.kernel = GetParam();
  // Widths of 1.5 (Gaussian: sigma) to 3.2 diameters, on a grid whose points are off the sites.
  const bool heaviside = GetParam() == KernelType::kHeaviside;
  o.width_m = GetParam() == KernelType::kGaussian ? 1.5 * d : 3.2 * d;
  o.grid.axes = {true, true, true};
  o.grid.cells = {15, 15, 15};
  const Fields f = coarse_grain(s, nullptr, o);
  const double support = GetParam() == KernelType::kGaussian ? 4.5 * d : 3.2 * d;
  // A Heaviside sphere counts lattice sites: its value jumps by one particle (1/137 of the
  // count at w = 3.2 d) whenever a site crosses its surface, so single points scatter by several
  // percent about pi/6 while their mean converges; smooth kernels average the lattice out.
  const double tol_point = heaviside ? 0.10 : 0.01;
  double sum = 0.0;
  int checked = 0;
  for (int iz = 0; iz < 15; ++iz)
    for (int iy = 0; iy < 15; ++iy)
      for (int ix = 0; ix < 15; ++ix) {
        const Eigen::Vector3d r(
            f.grid.coordinate_m[0][ix], f.grid.coordinate_m[1][iy], f.grid.coordinate_m[2][iz]);
        if ((r.array() < support).any() || (r.array() > 16 * d - support).any()) continue;
        const auto i = static_cast<Eigen::Index>(f.grid.index(ix, iy, iz));
        EXPECT_NEAR(
            f.solid_fraction[i], std::numbers::pi / 6.0, tol_point * std::numbers::pi / 6.0);
        EXPECT_NEAR(f.density_kg_per_m3[i] / f.solid_fraction[i], 2500.0, 1e-9);
        sum += f.solid_fraction[i];
        ++checked;
      }
  ASSERT_GT(checked, 100);
  EXPECT_NEAR(
      sum / checked, std::numbers::pi / 6.0, (heaviside ? 0.02 : 0.01) * std::numbers::pi / 6.0);
  // The 1D profile averages over x-y and sees the layers only through the kernel in z.
  o.grid.axes = {false, false, true};
  o.grid.cells = {1, 1, 64};
  const Fields p = coarse_grain(s, nullptr, o);
  for (int iz = 0; iz < 64; ++iz) {
    const double z = p.grid.coordinate_m[2][iz];
    if (z < support || z > 16 * d - support) continue;
    EXPECT_NEAR(p.solid_fraction[iz], std::numbers::pi / 6.0, 0.01 * std::numbers::pi / 6.0) << z;
  }
}

INSTANTIATE_TEST_SUITE_P(Kernels, FieldsByKernel, ::testing::ValuesIn(kAll), kname);

TEST(Fields, RandomBinaryPackingGivesItsKnownSolidFractionEverywhere) {
  particles::Box box;
  box.hi = Eigen::Vector3d(24e-3, 24e-3, 24e-3);
  // phi = 0.30 in total: 0.15 from each species (radii 0.58 / 0.85 mm as in the paper's beds).
  const double r1 = 0.58e-3, r2 = 0.85e-3;
  const double vol = box.size().prod();
  const int n1 = static_cast<int>(std::lround(0.15 * vol / sphere_volume(r1)));
  const int n2 = static_cast<int>(std::lround(0.15 * vol / sphere_volume(r2)));
  const particles::Snapshot s = test::random_periodic(box, n1, r1, n2, r2, 2500.0, 11);
  const double phi1 = n1 * sphere_volume(r1) / vol, phi2 = n2 * sphere_volume(r2) / vol;
  Options o;
  o.kernel = KernelType::kGaussian;
  o.width_m = 1.5e-3;
  o.periodic = {true, true, true};
  o.grid.axes = {false, false, true};
  o.grid.cells = {1, 1, 24};
  const Fields f = coarse_grain(s, nullptr, o);
  // Each 1D point averages a slab of ~4.5 mm x 24 x 24 mm holding ~300 particles: the random
  // scatter of phi there is a few percent.
  for (int iz = 0; iz < 24; ++iz) {
    EXPECT_NEAR(f.solid_fraction[iz], phi1 + phi2, 0.06 * (phi1 + phi2)) << iz;
    EXPECT_NEAR(f.solid_fraction_by_type.at(1)[iz], phi1, 0.12 * phi1) << iz;
    EXPECT_NEAR(f.solid_fraction_by_type.at(2)[iz], phi2, 0.15 * phi2) << iz;
  }
  // With periodic wrapping nothing is lost through the faces: the mean is exact up to the point
  // sampling of the kernel (the cut Gaussian's marginal has a kink at 3w).
  EXPECT_NEAR(f.solid_fraction.mean(), phi1 + phi2, 1e-4 * (phi1 + phi2));
  EXPECT_NEAR(f.solid_fraction_by_type.at(2).mean(), phi2, 1e-4 * phi2);
}

TEST(Fields, PeriodicGridAxesWrapTheKernel) {
  particles::Snapshot s;
  s.box.hi = Eigen::Vector3d(10e-3, 10e-3, 10e-3);
  add_particle(s, 1, Eigen::Vector3d(0.2e-3, 5e-3, 9.9e-3), 0.5e-3, 2e-6);
  Options o;
  o.kernel = KernelType::kLucy;
  o.width_m = 2e-3;
  o.grid.axes = {true, false, true};
  o.grid.cells = {50, 1, 50};
  const double open_mass =
      coarse_grain(s, nullptr, o).density_kg_per_m3.sum() * 0.2e-3 * 0.2e-3 * 10e-3;
  EXPECT_LT(open_mass, 0.5 * 2e-6);  // most of the kernel sticks out of a corner
  o.periodic = {true, false, true};
  const Fields f = coarse_grain(s, nullptr, o);
  EXPECT_NEAR(f.density_kg_per_m3.sum() * f.grid.cell_volume_m3(), 2e-6, 1e-6 * 2e-6);
  // The wrapped part appears at the opposite faces.
  EXPECT_GT(f.density_kg_per_m3[static_cast<Eigen::Index>(f.grid.index(49, 0, 0))], 0.0);
}

TEST(Fields, AveragedAxesCountParticlesInsideTheRegionOnly) {
  particles::Snapshot s;
  s.box.hi = Eigen::Vector3d(10e-3, 10e-3, 10e-3);
  add_particle(s, 1, Eigen::Vector3d(2e-3, 5e-3, 5e-3), 0.5e-3, 1e-6);
  add_particle(s, 1, Eigen::Vector3d(8e-3, 5e-3, 5e-3), 0.5e-3, 1e-6);
  Options o;
  o.kernel = KernelType::kGaussian;
  o.width_m = 1e-3;
  o.grid.cells = {1, 1, 100};
  const Fields all = coarse_grain(s, nullptr, o);
  EXPECT_NEAR(all.density_kg_per_m3.sum() * all.grid.cell_volume_m3(), 2e-6, 1e-4 * 2e-6);
  particles::Box half = s.box;
  half.hi[0] = 5e-3;  // x window [0, 5] mm: only the first particle, divided by the half area
  o.grid.region = half;
  const Fields left = coarse_grain(s, nullptr, o);
  EXPECT_NEAR(left.density_kg_per_m3.sum() * left.grid.cell_volume_m3(), 1e-6, 1e-4 * 1e-6);
  EXPECT_NEAR(left.density_kg_per_m3.maxCoeff(),
              all.density_kg_per_m3.maxCoeff(),
              1e-9 * all.density_kg_per_m3.maxCoeff());
}

/// Simple cubic bed moving with drift U plus a fluctuation +-a per component in a pattern whose
/// layer means and cross-correlations vanish: u = U and sigma_k = rho a^2 I exactly in 1D.
particles::Snapshot drifting_lattice(const Eigen::Vector3d& U, double a) {
  const int n = 8;
  particles::Snapshot s = test::simple_cubic(n, n, 12, 1e-3, 2500.0);
  for (int iz = 0; iz < 12; ++iz)
    for (int iy = 0; iy < n; ++iy)
      for (int ix = 0; ix < n; ++ix) {
        const double sx = ix % 2 ? -1.0 : 1.0, sy = iy % 2 ? -1.0 : 1.0,
                     sz = (ix + iy) % 2 ? -1.0 : 1.0;
        s.velocity_m_per_s[static_cast<std::size_t>(test::sc_id(n, n, ix, iy, iz) - 1)] =
            U + a * Eigen::Vector3d(sx, sy, sz);
      }
  return s;
}

TEST(Fields, KineticStressOfAKnownFluctuation) {
  const Eigen::Vector3d U(0.3, -0.1, 0.05);
  const double a = 0.02;
  const particles::Snapshot s = drifting_lattice(U, a);
  for (KineticReference ref : {KineticReference::kParticle, KineticReference::kFieldPoint}) {
    for (KernelType kt : kAll) {
      Options o;
      o.kernel = kt;
      o.width_m = 1.2e-3;
      o.kinetic_reference = ref;
      o.grid.cells = {1, 1, 48};
      const Fields f = coarse_grain(s, nullptr, o);
      ASSERT_TRUE(f.with_velocity);
      for (Eigen::Index i = 0; i < f.density_kg_per_m3.size(); ++i) {
        const double rho = f.density_kg_per_m3[i];
        if (!(rho > 1.0)) continue;
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(f.velocity_m_per_s(i, c), U[c], 1e-12);
        for (int p = 0; p < 3; ++p)
          for (int q = 0; q < 3; ++q)
            EXPECT_NEAR(f.kinetic_stress_pa(i, component(p, q)) / rho, p == q ? a * a : 0.0, 1e-12)
                << to_string(kt) << " " << p << q;
        EXPECT_NEAR(f.pressure_pa[i], rho * a * a, 1e-12 * rho);
      }
    }
  }
}

TEST(Fields, KineticStressOfRandomFluctuationsIn3D) {
  // Gaussian velocities about a drift: sigma_k / rho -> diag(s^2) within sampling error.
  particles::Snapshot s = test::simple_cubic(30, 30, 30, 1e-3, 2500.0);
  std::mt19937 rng(5);
  const Eigen::Vector3d sd(0.01, 0.02, 0.03), U(1.0, 0.0, -0.5);
  std::normal_distribution<double> g(0.0, 1.0);
  for (auto& v : s.velocity_m_per_s)
    v = U + Eigen::Vector3d(sd[0] * g(rng), sd[1] * g(rng), sd[2] * g(rng));
  Options o;
  o.kernel = KernelType::kLucy;
  o.width_m = 6e-3;  // ~ 450 particles per kernel: sampling error ~ 7 % of s^2
  o.grid.axes = {true, true, true};
  o.grid.cells = {3, 3, 3};
  const Fields f = coarse_grain(s, nullptr, o);
  const auto i = static_cast<Eigen::Index>(f.grid.index(1, 1, 1));
  const double rho = f.density_kg_per_m3[i];
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(f.velocity_m_per_s(i, c), U[c], 4.0 * sd[c] / std::sqrt(200.0));
    EXPECT_NEAR(f.kinetic_stress_pa(i, component(c, c)) / rho, sd[c] * sd[c], 0.3 * sd[c] * sd[c]);
  }
  EXPECT_NEAR(f.kinetic_stress_pa(i, component(0, 2)) / rho, 0.0, 0.3 * sd[0] * sd[2]);
}

TEST(Fields, ShearIsNotAFluctuationAboutTheLocalVelocity) {
  // Steady shear u_x = g z with no fluctuation. About the velocity at the particle the kinetic
  // stress vanishes; about the velocity at the field point it picks up rho g^2 <(z_i - z)^2>_psi.
  particles::Snapshot s = test::simple_cubic(6, 6, 40, 1e-3, 2500.0);
  const double gdot = 50.0;
  for (std::size_t i = 0; i < s.size(); ++i)
    s.velocity_m_per_s[i] = Eigen::Vector3d(gdot * s.position_m[i][2], 0, 0);
  Options o;
  o.kernel = KernelType::kGaussian;
  o.width_m = 2e-3;
  o.grid.cells = {1, 1, 160};
  o.kinetic_reference = KineticReference::kFieldPoint;
  const Fields at_field = coarse_grain(s, nullptr, o);
  o.kinetic_reference = KineticReference::kParticle;
  const Fields at_particle = coarse_grain(s, nullptr, o);
  const Eigen::Index mid = 80;
  const double rho = at_field.density_kg_per_m3[mid];
  // Variance of a unit-sigma Gaussian cut at 3 sigma, sampled on layers 1 mm apart: ~ w^2.
  EXPECT_NEAR(at_field.kinetic_stress_pa(mid, 0) / (rho * gdot * gdot * 4e-6), 1.0, 0.15);
  EXPECT_LT(std::abs(at_particle.kinetic_stress_pa(mid, 0)),
            1e-3 * at_field.kinetic_stress_pa(mid, 0));
  EXPECT_NEAR(
      at_particle.velocity_m_per_s(mid, 0), gdot * at_particle.grid.coordinate_m[2][mid], 1e-4);
}

TEST(Fields, WithoutVelocitiesThereIsNoKineticPart) {
  particles::Snapshot s = test::simple_cubic(4, 4, 4, 1e-3, 2500.0);
  s.velocity_m_per_s.clear();
  const Fields f = coarse_grain(s, nullptr, Options{});
  EXPECT_FALSE(f.with_velocity);
  EXPECT_EQ(f.kinetic_stress_pa.abs().maxCoeff(), 0.0);
  EXPECT_EQ(f.momentum_kg_per_m2_s.abs().maxCoeff(), 0.0);
  EXPECT_GT(f.density_kg_per_m3.maxCoeff(), 0.0);
}

TEST(Fields, VelocityIsZeroAndFlaggedWhereThereIsNoMass) {
  particles::Snapshot s;
  s.box.hi = Eigen::Vector3d(10e-3, 10e-3, 40e-3);
  add_particle(s, 1, Eigen::Vector3d(5e-3, 5e-3, 5e-3), 0.5e-3, 1e-6, Eigen::Vector3d(1, 2, 3));
  Options o;
  o.width_m = 1e-3;
  const Fields f = coarse_grain(s, nullptr, o);
  EXPECT_TRUE(f.has_mass[12]);
  EXPECT_NEAR(f.velocity_m_per_s(12, 2), 3.0, 1e-12);
  EXPECT_FALSE(f.has_mass[90]);
  EXPECT_EQ(f.velocity_m_per_s.row(90).abs().maxCoeff(), 0.0);
}

TEST(Fields, ResultsDoNotDependOnTheThreadCount) {
  particles::Snapshot s = random_cloud(2000, 9);
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0.0, 0.1);
  for (auto& v : s.velocity_m_per_s) v = Eigen::Vector3d(g(rng), g(rng), g(rng));
  particles::Contacts c;
  c.source = "contacts";
  for (std::size_t i = 0; i + 1 < s.size(); i += 2) {
    s.position_m[i + 1] = s.position_m[i] + Eigen::Vector3d(0.6e-3, 0.2e-3, 0.7e-3);
    c.id_i.push_back(s.id[i]);
    c.id_j.push_back(s.id[i + 1]);
    c.force_on_i_n.push_back(Eigen::Vector3d(g(rng), g(rng), g(rng)));
  }
  Options o;
  o.kernel = KernelType::kLucy;
  o.width_m = 1.1e-3;
  o.grid.axes = {true, false, true};
  o.grid.cells = {37, 1, 53};
  o.threads = 1;
  const Fields one = coarse_grain(s, &c, o);
  o.threads = 3;
  const Fields three = coarse_grain(s, &c, o);
  EXPECT_TRUE((one.density_kg_per_m3 == three.density_kg_per_m3).all());
  EXPECT_TRUE((one.kinetic_stress_pa == three.kinetic_stress_pa).all());
  EXPECT_TRUE((one.contact_stress_pa == three.contact_stress_pa).all());
  EXPECT_GT(one.contact_stress_pa.abs().maxCoeff(), 0.0);
}

TEST(Fields, TimeAverageIsTheMeanOfTheFields) {
  particles::Snapshot a = test::simple_cubic(4, 4, 8, 1e-3, 2500.0);
  particles::Snapshot b = a;
  for (auto& v : a.velocity_m_per_s) v = Eigen::Vector3d(1, 0, 0);
  for (std::size_t i = 0; i < b.size(); ++i) {
    b.position_m[i][2] += 0.3e-3;
    b.velocity_m_per_s[i] = Eigen::Vector3d(0, 0, 2);
  }
  a.time_s = 1.0;
  b.time_s = 2.0;
  Options o;
  o.kernel = KernelType::kGaussian;
  o.width_m = 1e-3;
  o.grid.cells = {1, 1, 40};
  const Fields fa = coarse_grain(a, nullptr, o), fb = coarse_grain(b, nullptr, o);
  const particles::Snapshot both[] = {a, b};
  const Fields avg = coarse_grain_average(both, {}, o);
  EXPECT_EQ(avg.snapshots, 2u);
  EXPECT_DOUBLE_EQ(avg.time_s, 1.5);
  EXPECT_TRUE(
      ((avg.density_kg_per_m3 - 0.5 * (fa.density_kg_per_m3 + fb.density_kg_per_m3)).abs() < 1e-9)
          .all());
  const Eigen::Index i = 20;
  const Eigen::Vector3d j =
      0.5 * (fa.momentum_kg_per_m2_s.row(i) + fb.momentum_kg_per_m2_s.row(i)).transpose();
  EXPECT_NEAR(avg.velocity_m_per_s(i, 0), j[0] / avg.density_kg_per_m3[i], 1e-12);
  EXPECT_NEAR(avg.velocity_m_per_s(i, 2), j[2] / avg.density_kg_per_m3[i], 1e-12);
  // A box that moved between dumps gives another grid: refused unless the region is fixed.
  particles::Snapshot c = a;
  c.box.hi[2] += 1e-3;
  TimeAverage t;
  t.add(fa);
  EXPECT_INPUT_ERROR(t.add(coarse_grain(c, nullptr, o)),
                     "simple_cubic: its coarse-graining grid (region or cells) differs from the "
                     "first snapshot's (the box changed between dumps? set the region explicitly)");
  o.grid.region = a.box;
  t.add(coarse_grain(c, nullptr, o));
  EXPECT_EQ(t.count(), 2u);
  EXPECT_INPUT_ERROR(TimeAverage{}.result(), "time average: no snapshots to average");
}

TEST(Fields, GridOptions) {
  particles::Box box;
  box.hi = Eigen::Vector3d(0.2, 0.01, 0.2);
  GridOptions go;
  go.axes = parse_axes("xz", "--grid");
  go.spacing_m = {3e-3, 0.0, 1e-3};
  const Grid g = make_grid(go, box);
  EXPECT_EQ(g.n[0], 67);
  EXPECT_EQ(g.n[1], 1);
  EXPECT_EQ(g.n[2], 200);
  EXPECT_NEAR(g.spacing_m[0], 0.2 / 67, 1e-15);
  EXPECT_DOUBLE_EQ(g.spacing_m[1], 0.01);  // averaged: the window's extent
  EXPECT_NEAR(g.coordinate_m[2][0], 0.5e-3, 1e-15);
  EXPECT_EQ(g.coordinate_m[1].size(), 0);
  EXPECT_EQ(to_string(g.axes), "xz");
  EXPECT_EQ(to_string(parse_axes("o", "--grid")), "o");
  try {
    parse_axes("zx", "--grid");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(
        e.what(),
        "--grid: expected grid axes as x, y, z in that order (z, xz, xyz, ...) or o, got 'zx'");
  }
  go.cells = {0, 1, 1};
  go.spacing_m = {0, 0, 0};
  EXPECT_INPUT_ERROR(make_grid(go, box),
                     "coarse-graining grid cells along x: expected 1 to 1e7, got 0");
  EXPECT_INPUT_ERROR(make_grid(GridOptions{}, particles::Box{}),
                     "coarse-graining region: expected lo < hi along x, got [0, 0] m (an empty "
                     "box? set GridOptions::region)");
}

// A snapshot built in code is checked by particles::check_frame, as a SnapshotSource checks
// what it reads; coarse-graining adds only what it needs beyond that.
TEST(Fields, BadSnapshotsNameTheirSource) {
  particles::Snapshot s = test::simple_cubic(2, 2, 2, 1e-3, 2500.0);
  s.source = "dump.100.txt:1";
  s.mass_kg[3] = -1.0;
  try {
    coarse_grain(s, nullptr, Options{});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "dump.100.txt:1: mass of entry 3 must be finite and > 0, got -1.000000");
  }
  s = test::simple_cubic(2, 2, 2, 1e-3, 2500.0);
  s.source = "dump.100.txt:1";
  s.radius_m.pop_back();
  try {
    coarse_grain(s, nullptr, Options{});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "dump.100.txt:1: radius has 7 entries, expected 8 (or none)");
  }
  s = test::simple_cubic(2, 2, 2, 1e-3, 2500.0);
  s.source = "dump.100.txt:1";
  s.radius_m.clear();  // optional in a snapshot, needed here
  EXPECT_INPUT_ERROR(coarse_grain(s, nullptr, Options{}),
                     "dump.100.txt:1: the snapshot has no radius (or diameter) column, needed for "
                     "the solid fraction");
  s = test::simple_cubic(2, 2, 2, 1e-3, 2500.0);
  s.source = "dump.100.txt:1";
  s.mass_kg.clear();
  EXPECT_INPUT_ERROR(
      coarse_grain(s, nullptr, Options{}),
      "dump.100.txt:1: the snapshot has no mass (or density) column, needed for the density");
  Options o;
  o.threads = 0;
  EXPECT_INPUT_ERROR(coarse_grain(test::simple_cubic(2, 2, 2, 1e-3, 2500.0), nullptr, o),
                     "coarse-graining threads: expected 1 to 1024, got 0");
  o = Options{};
  o.width_m = -1.0;
  EXPECT_INPUT_ERROR(coarse_grain(test::simple_cubic(2, 2, 2, 1e-3, 2500.0), nullptr, o),
                     "coarse-graining width: expected a finite width > 0 m, got -1");
}

}  // namespace
}  // namespace fingering::coarsegrain
