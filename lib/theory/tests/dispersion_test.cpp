// Dispersion relations: limits, residuals, agreement between Eq. (8) and the exact relation, and a
// parameter sweep. Ground truth here is built independently of the library: closed-form limits,
// the printed form of Eq. (8), and the 4×4 interface determinant of the linearised two-fluid
// problem (derived from the boundary conditions, evaluated with Eigen).
#include "fingering/theory/dispersion.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "fingering/core/error.hpp"

namespace fingering::theory {
namespace {

constexpr double kPi = std::numbers::pi;

// k in cycles/mm → K in rad/m.
double K_of(double k_per_mm) { return 2.0 * kPi * k_per_mm * 1e3; }

Bed paper_bed(double eta_h, double eta_l) { return with_viscosities(Bed{}, eta_h, eta_l); }

double inviscid_n(const Bed& b, double K) { return std::sqrt(b.atwood() * b.g * K); }

std::vector<double> logspace(double lo, double hi, int count) {
  std::vector<double> v;
  for (int i = 0; i < count; ++i) {
    v.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / (count - 1)));
  }
  return v;
}

// Eq. (8) with the pairing in M swapped (η_L with m_L, η_H with m_H): the "obvious" reading
// that is NOT the exact relation. Used to show the comparison below can fail.
double swapped_eq8_root(const Bed& b, double K) {
  const double a = b.heavy(), c = b.light(), S = b.density_sum();
  const double drive = b.g * b.density_difference() * K;
  auto F = [&](double n) {
    const double M =
        1.0 /
            (b.eta_light * K + std::sqrt(b.eta_light * b.eta_light * K * K + c * n * b.eta_light)) +
        1.0 /
            (b.eta_heavy * K + std::sqrt(b.eta_heavy * b.eta_heavy * K * K + a * n * b.eta_heavy));
    return (S * n * n - drive) * M + 4.0 * n * K;
  };
  double lo = 1e-12, hi = inviscid_n(b, K);
  for (int i = 0; i < 200; ++i) {  // bisection, F increasing
    const double mid = 0.5 * (lo + hi);
    (F(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The interface determinant of the linearised problem (perturbations ∝ exp(iKx + nt); heavy
// fluid H above z = 0, light fluid L below). Vertical velocity
//   w_H = A e^{−Kz} + B e^{−q_H z},   w_L = C e^{Kz} + D e^{q_L z},   q² = K² + nρ/μ.
// Rows: w continuous; Dw continuous (u = (i/K) Dw); tangential stress μ(D² + K²)w continuous;
// normal stress Δ[ρ n Dw − μ(D² − 3K²)Dw] + K²(gΔρ − TK²) w/n = 0. Densities × φ.
double interface_determinant(const Bed& b, double K, double n) {
  const double rH = b.heavy(), rL = b.light(), mH = b.eta_heavy, mL = b.eta_light;
  const double qH = std::sqrt(K * K + n * rH / mH), qL = std::sqrt(K * K + n * rL / mL);
  const double G = K * K * (b.g * (rH - rL) - b.surface_tension * K * K) / n;
  Eigen::Matrix4d m;
  m << 1, 1, -1, -1,                                                                     //
      -K, -qH, -K, -qL,                                                                  //
      2 * mH * K * K, mH * (qH * qH + K * K), -2 * mL * K * K, -mL * (qL * qL + K * K),  //
      -(rH * n * K + 2 * mH * K * K * K) + G, -2 * mH * K * K * qH + G,
      -(rL * n * K + 2 * mL * K * K * K), -2 * mL * K * K * qL;
  return m.partialPivLu().determinant();
}

TEST(Dispersion, ZeroViscosityIsTheInviscidBoundExactly) {
  for (double k : {1e-4, 0.015, 1.0}) {
    const double K = K_of(k);
    const Bed b = paper_bed(0.0, 0.0);
    const double expect = std::sqrt((6000.0 - 2500.0) / (6000.0 + 2500.0) * 9.81 * K);
    for (Model m : {Model::kEq8, Model::kEq10, Model::kInviscid, Model::kChandrasekhar}) {
      const GrowthRate r = growth_rate(m, b, K);
      EXPECT_NEAR(r.n, expect, 1e-14 * expect) << model_name(m) << " k=" << k;
      EXPECT_EQ(r.status, RootStatus::kClosedForm);
    }
  }
}

TEST(Dispersion, SmallViscosityTendsToTheInviscidRate) {
  const double K = K_of(0.015);
  const double n_inv = inviscid_n(Bed{}, K);
  double previous_gap = 1.0;
  for (double eta : {1e-2, 1e-4, 1e-6, 1e-8}) {
    const double n = growth_rate(Model::kEq8, paper_bed(eta, eta), K).n;
    const double gap = (n_inv - n) / n_inv;
    EXPECT_GT(gap, 0.0) << eta;           // viscosity only slows growth
    EXPECT_LT(gap, previous_gap) << eta;  // and less so the smaller it is
    previous_gap = gap;
  }
  EXPECT_LT(previous_gap, 1e-3);
}

TEST(Dispersion, LargeViscosityTendsToTheViscousAsymptote) {
  // n → gφ(ρ_H−ρ_L) / (2K(η_H+η_L)), also for η_H ≠ η_L.
  for (double ratio : {1.0, 0.1, 10.0}) {
    for (double k : {0.015, 1.0}) {
      const double K = K_of(k);
      const double eta_l = 1e3, eta_h = ratio * eta_l;
      const Bed b = paper_bed(eta_h, eta_l);
      const double asymptote = 9.81 * 0.6 * 3500.0 / (2.0 * K * (eta_h + eta_l));
      for (Model m : {Model::kEq8, Model::kEq10, Model::kChandrasekhar}) {
        const double n = growth_rate(m, b, K).n;
        EXPECT_NEAR(n / asymptote, 1.0, 2e-3) << model_name(m) << " ratio " << ratio << " k " << k;
        EXPECT_LE(n, asymptote * (1 + 1e-12));  // it is an upper bound
      }
    }
  }
}

TEST(Dispersion, Eq8ResidualAtTheRootIsRoundOff) {
  // Relative to the buoyancy term gφ(ρ_H−ρ_L)K, with Eq. (8) evaluated in its printed form.
  for (double eta : logspace(1e-3, 1e3, 7)) {
    for (double ratio : {1.0, 0.01, 100.0}) {
      for (double k : logspace(1e-4, 1.0, 9)) {
        const Bed b = paper_bed(ratio * eta, eta);
        const GrowthRate r = growth_rate(Model::kEq8, b, K_of(k));
        ASSERT_EQ(r.status, RootStatus::kConverged) << eta << " " << ratio << " " << k;
        EXPECT_LT(eq8_relative_residual(b, K_of(k), r.n), 1e-10) << eta << " " << ratio << " " << k;
        EXPECT_LT(r.relative_residual, 1e-12);
        // The residual is not trivially small: 1 % off the root it is large.
        EXPECT_GT(eq8_relative_residual(b, K_of(k), 1.01 * r.n), 1e-4);
      }
    }
  }
}

TEST(Dispersion, Eq10ApproachesEq8AtHighWavenumberAndBoundsItEverywhere) {
  const Bed b = paper_bed(1.98, 1.98);
  double previous = 1.0;
  for (double k : {0.01, 0.03, 0.1, 0.3, 1.0}) {
    const double n8 = growth_rate(Model::kEq8, b, K_of(k)).n;
    const double n10 = growth_rate(Model::kEq10, b, K_of(k)).n;
    const double rel = (n10 - n8) / n8;
    EXPECT_GE(rel, 0.0) << k;  // Eq. (10) freezes M at n = 0, which overestimates n
    EXPECT_LT(rel, previous) << k;
    previous = rel;
  }
  EXPECT_LT(previous, 1e-3);  // at k = 1 mm⁻¹
  // ...while near the fastest mode the simplification is far off.
  const double n8 = growth_rate(Model::kEq8, b, K_of(0.015)).n;
  const double n10 = growth_rate(Model::kEq10, b, K_of(0.015)).n;
  EXPECT_GT((n10 - n8) / n8, 0.1);
}

TEST(Dispersion, Eq8EqualsTheExactTwoFluidRelationAlsoForUnequalViscosities) {
  double worst = 0.0, worst_swapped = 0.0;
  for (double eta : logspace(1e-3, 1e3, 7)) {
    for (double ratio : {1.0, 3.0, 1.0 / 3.0, 1e-3, 1e3}) {
      for (double k : logspace(1e-4, 1.0, 7)) {
        const Bed b = paper_bed(ratio * eta, eta);
        const double K = K_of(k);
        const GrowthRate e8 = growth_rate(Model::kEq8, b, K);
        const GrowthRate ch = growth_rate(Model::kChandrasekhar, b, K);
        ASSERT_EQ(ch.status, RootStatus::kConverged);
        worst = std::max(worst, std::fabs(e8.n - ch.n) / ch.n);
        if (ratio != 1.0) {
          worst_swapped = std::max(worst_swapped, std::fabs(swapped_eq8_root(b, K) - ch.n) / ch.n);
        }
      }
    }
  }
  // Algebraically, Chandrasekhar's left side = −α₁α₂PQ/(μ_Hμ_L n (q_H+K)(q_L+K)) × Eq. (8)'s left
  // side (docs/theory.md), a non-vanishing factor: the roots coincide to round-off.
  EXPECT_LT(worst, 1e-13);
  // The pairing of η and m in Eq. (9) matters: swapping it is far from exact.
  EXPECT_GT(worst_swapped, 0.5);
}

TEST(Dispersion, ChandrasekharRootZeroesTheInterfaceDeterminant) {
  for (double eta_h : {0.5, 2.0}) {
    for (double eta_l : {0.3, 2.0}) {
      for (double k : {0.005, 0.015, 0.05}) {
        for (double T : {0.0, 0.02}) {
          Bed b = paper_bed(eta_h, eta_l);
          b.surface_tension = T;
          const double K = K_of(k);
          const double n = growth_rate(Model::kChandrasekhar, b, K).n;
          ASSERT_GT(n, 0.0);
          const double below = interface_determinant(b, K, n * (1 - 1e-7));
          const double above = interface_determinant(b, K, n * (1 + 1e-7));
          EXPECT_LT(below * above, 0.0) << eta_h << " " << eta_l << " " << k << " T " << T;
          // ...and no sign change 1 % away (the bracket above is meaningful).
          EXPECT_GT(interface_determinant(b, K, n * 0.99) * below, 0.0);
          EXPECT_GT(interface_determinant(b, K, n * 1.01) * above, 0.0);
        }
      }
    }
  }
}

TEST(Dispersion, SurfaceTensionSlowsAndFinallyHoldsEveryMode) {
  Bed b = paper_bed(0.0, 0.0);
  b.surface_tension = 0.05;
  const double D = b.density_difference();
  const double K = K_of(0.015);
  const double expect = std::sqrt(K * (9.81 * D - 0.05 * K * K) / b.density_sum());
  EXPECT_NEAR(growth_rate(Model::kInviscid, b, K).n, expect, 1e-13 * expect);
  EXPECT_NEAR(growth_rate(Model::kChandrasekhar, b, K).n, expect, 1e-13 * expect);
  // Beyond the capillary cut-off K² = gΔ/T nothing grows, and that is reported, not NaN.
  const double K_cut = std::sqrt(9.81 * D / 0.05);
  for (Model m : {Model::kInviscid, Model::kChandrasekhar}) {
    const GrowthRate r = growth_rate(m, b, 1.01 * K_cut);
    EXPECT_EQ(r.status, RootStatus::kStable);
    EXPECT_EQ(r.n, 0.0);
  }
  // Viscous: surface tension reduces n.
  Bed v = paper_bed(1.0, 2.0);
  const double n0 = growth_rate(Model::kChandrasekhar, v, K).n;
  v.surface_tension = 0.05;
  EXPECT_LT(growth_rate(Model::kChandrasekhar, v, K).n, n0);
  v.surface_tension = 1e3;  // cut-off below K
  EXPECT_EQ(growth_rate(Model::kChandrasekhar, v, K).status, RootStatus::kStable);
}

TEST(Dispersion, SweepHasNoNaNAndNoFailedRoot) {
  // η 1e-3…1e3 Pa·s, k 1e-4…1 mm⁻¹, several ratios, every model: finite n inside the provable
  // bounds 0 < n <= min(sqrt(AgK), gΔ/(2K(η_H+η_L))), Eq. 8 below Eq. 10.
  int points = 0;
  for (double eta : logspace(1e-3, 1e3, 25)) {
    for (double ratio : {1.0, 0.1, 10.0, 0.0, 1e6}) {
      for (double k : logspace(1e-4, 1.0, 25)) {
        const Bed b = paper_bed(ratio * eta, eta);
        const double K = K_of(k);
        const double bound =
            std::min(inviscid_n(b, K), 9.81 * b.density_difference() / (2.0 * K * b.eta_sum()));
        double n10 = 0.0;
        for (Model m : {Model::kEq10, Model::kEq8, Model::kChandrasekhar}) {
          const GrowthRate r = growth_rate(m, b, K);
          ASSERT_TRUE(std::isfinite(r.n)) << model_name(m) << eta << " " << ratio << " " << k;
          ASSERT_NE(r.status, RootStatus::kNoConvergence) << model_name(m);
          ASSERT_GT(r.n, 0.0);
          ASSERT_LE(r.n, bound * (1 + 1e-12)) << model_name(m);
          if (m == Model::kEq10) n10 = r.n;
          if (m == Model::kEq8) {
            ASSERT_LE(r.n, n10 * (1 + 1e-14));
            ASSERT_LT(r.relative_residual, 1e-12);
          }
          if (m == Model::kChandrasekhar) {
            ASSERT_LT(r.relative_residual, 1e-12);
          }
          ++points;
        }
      }
    }
  }
  EXPECT_EQ(points, 25 * 5 * 25 * 3);
}

TEST(Dispersion, OneViscosityZeroIsFine) {
  for (double k : {1e-3, 0.015, 0.5}) {
    const double K = K_of(k);
    for (auto [h, l] : {std::pair{0.0, 2.0}, std::pair{2.0, 0.0}}) {
      const Bed b = paper_bed(h, l);
      const double n8 = growth_rate(Model::kEq8, b, K).n;
      const double nc = growth_rate(Model::kChandrasekhar, b, K).n;
      EXPECT_NEAR(n8, nc, 1e-11 * nc);
      EXPECT_LT(n8, inviscid_n(b, K));
    }
  }
}

TEST(Dispersion, BadInputNamesTheQuantity) {
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  Bed b = paper_bed(1.0, 1.0);
  b.phi = 1.5;
  EXPECT_EQ(message([&] { growth_rate(Model::kEq8, b, 10.0); }),
            "phi = 1.5: expected a solid fraction in (0, 1]");
  b = paper_bed(1.0, 1.0);
  b.rho_heavy = 2000;
  EXPECT_EQ(message([&] { growth_rate(Model::kEq8, b, 10.0); }),
            "rho_heavy = 2000 <= rho_light = 2500 kg/m^3: stable, no mode grows (the upper layer "
            "must be the denser one)");
  b = paper_bed(-1.0, 1.0);
  EXPECT_EQ(message([&] { growth_rate(Model::kEq8, b, 10.0); }),
            "eta_heavy = -1: expected a viscosity >= 0 Pa s (set it)");
  EXPECT_EQ(message([&] { growth_rate(Model::kEq10, Bed{}, 10.0); }),
            "eta_heavy = nan: expected a viscosity >= 0 Pa s (set it)");
  EXPECT_EQ(message([&] { growth_rate(Model::kEq8, paper_bed(1, 1), 0.0); }),
            "K = 0 rad/m: expected a finite angular wavenumber > 0");
  b = paper_bed(1.0, 1.0);
  b.surface_tension = 0.1;
  EXPECT_EQ(
      message([&] { growth_rate(Model::kEq8, b, 10.0); }),
      "surface_tension: the eq8 model has no surface tension (use chandrasekhar or inviscid)");
  EXPECT_NO_THROW(growth_rate(Model::kInviscid, Bed{}, 10.0));  // needs no viscosity
  EXPECT_EQ(message([] { parse_model("eq9", "--model"); }),
            "--model: expected one of eq8, eq10, inviscid, chandrasekhar, got 'eq9'");
  EXPECT_EQ(parse_model("chandrasekhar", "--model"), Model::kChandrasekhar);
}

TEST(Dispersion, BatchEqualsSingle) {
  const Bed b = paper_bed(1.5, 2.5);
  const std::vector<double> K = {K_of(0.01), K_of(0.02), K_of(0.2)};
  const auto rs = growth_rates(Model::kEq8, b, K);
  ASSERT_EQ(rs.size(), 3u);
  for (std::size_t i = 0; i < K.size(); ++i)
    EXPECT_EQ(rs[i].n, growth_rate(Model::kEq8, b, K[i]).n);
}

}  // namespace
}  // namespace fingering::theory
