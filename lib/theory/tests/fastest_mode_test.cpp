// Fastest-growing modes: Eq. (10)'s numerical maximum against the closed form Eq. (12), the
// Eq. (11) erratum, brute-force grids for Eq. (8), and the inviscid case that has no maximum.
#include "fingering/theory/fastest_mode.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fingering/theory/dispersion.hpp"
#include "fingering/theory/viscosity.hpp"

namespace fingering::theory {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(FastestMode, Eq10MaximumReproducesEq12) {
  for (double eta : {0.01, 1.98, 100.0}) {
    for (double ratio : {1.0, 0.2, 5.0}) {
      const Bed b = with_viscosities(Bed{}, ratio * eta, eta);
      const FastestMode fm = fastest_mode(Model::kEq10, b);
      ASSERT_TRUE(fm.found()) << fm.note;
      // Eq. (12) evaluated here from its printed form, independently of the library.
      const double sum = (1 + ratio) * eta;
      const double lambda12 =
          2 * kPi * std::cbrt(8 * sum * sum / (0.36 * (6000.0 * 6000.0 - 2500.0 * 2500.0) * 9.81));
      EXPECT_NEAR(fm.wavelength() / lambda12, 1.0, 1e-7) << eta << " " << ratio;
      EXPECT_NEAR(lambda_from_eta_eq12(b) / lambda12, 1.0, 1e-14);
    }
  }
}

TEST(FastestMode, Eq11AsCorrectedHoldsAtTheMaximumAndAsPrintedDoesNot) {
  const Bed b = with_viscosity(Bed{}, 1.98);
  const FastestMode fm = fastest_mode(Model::kEq10, b);
  ASSERT_TRUE(fm.found());
  // Corrected: K_c = φ(ρ_H−ρ_L) g / (4 n(K_c)(η_H+η_L)).
  EXPECT_NEAR(eq11_kc(b, fm.n) / fm.K, 1.0, 1e-7);
  EXPECT_NEAR(0.6 * 3500.0 * 9.81 / (4 * fm.n * 2 * 1.98) / fm.K, 1.0, 1e-7);
  // As printed, (φρ_H + φρ_L) g / (4 n (η_H+η_L)), it is off by (ρ_H+ρ_L)/(ρ_H−ρ_L) = 2.43.
  const double printed = eq11_kc_as_printed(b, fm.n) / fm.K;
  EXPECT_NEAR(printed, 8500.0 / 3500.0, 1e-6);
  EXPECT_GT(std::fabs(printed - 1.0), 1.0);
  // Substituting the corrected Eq. (11) into Eq. (10) gives Eq. (12) exactly: with
  // n = gΔ/(4ηΣ K), Eq. (10) holds only at K³ = gSΔ/(8ηΣ²).
  const double S = b.density_sum(), D = b.density_difference(), es = b.eta_sum();
  const double K12 = std::cbrt(9.81 * S * D / (8 * es * es));
  const double n11 = 9.81 * D / (4 * es * K12);
  EXPECT_NEAR(n11 * n11 + 2 * es / S * K12 * K12 * n11 - 9.81 * K12 * D / S,
              0.0,
              1e-12 * 9.81 * K12 * D / S);
}

TEST(FastestMode, Eq8MaximumBeatsAFineGrid) {
  for (double ratio : {1.0, 0.1, 10.0}) {
    const Bed b = with_viscosities(Bed{}, ratio * 1.98, 1.98);
    const FastestMode fm = fastest_mode(Model::kEq8, b);
    ASSERT_TRUE(fm.found()) << fm.note;
    double best_K = 0, best_n = 0;
    for (int i = 0; i <= 4000; ++i) {  // k from 1e-3 to 1 mm⁻¹, log grid
      const double K = 2 * kPi * 1e3 * std::pow(10.0, -3.0 + 3.0 * i / 4000.0);
      const double n = growth_rate(Model::kEq8, b, K).n;
      if (n > best_n) best_n = n, best_K = K;
      EXPECT_LE(n, fm.n * (1 + 1e-14));
    }
    EXPECT_NEAR(best_K / fm.K, 1.0, 2e-3);  // grid spacing 0.17 %
    EXPECT_NEAR(best_n / fm.n, 1.0, 1e-5);
    // The Chandrasekhar relation has the same maximum.
    const FastestMode ch = fastest_mode(Model::kChandrasekhar, b);
    EXPECT_NEAR(ch.K / fm.K, 1.0, 1e-6);
    EXPECT_NEAR(ch.n / fm.n, 1.0, 1e-12);
  }
}

TEST(FastestMode, Eq8MaximumScalesAsEtaToTheMinusTwoThirds) {
  // Dimensional analysis: K_max ∝ (g ρ²/η²)^(1/3) and n_max ∝ η^(−1/3) at fixed densities/ratio.
  const FastestMode a = fastest_mode(Model::kEq8, with_viscosity(Bed{}, 1.0));
  const FastestMode b = fastest_mode(Model::kEq8, with_viscosity(Bed{}, 8.0));
  EXPECT_NEAR(b.K / a.K, 0.25, 1e-7);
  EXPECT_NEAR(b.n / a.n, 0.5, 1e-12);
}

TEST(FastestMode, InviscidHasNoMaximumUnlessSurfaceTensionActs) {
  const FastestMode inv = fastest_mode(Model::kInviscid, Bed{});
  EXPECT_EQ(inv.status, MaxStatus::kNoMaximum);
  EXPECT_FALSE(inv.found());
  EXPECT_NE(inv.note.find("no fastest-growing mode"), std::string::npos);
  EXPECT_EQ(fastest_mode(Model::kEq8, with_viscosity(Bed{}, 0.0)).status, MaxStatus::kNoMaximum);
  Bed t = with_viscosity(Bed{}, 0.0);
  t.surface_tension = 0.07;
  for (Model m : {Model::kInviscid, Model::kChandrasekhar}) {
    const FastestMode fm = fastest_mode(m, t);
    ASSERT_TRUE(fm.found()) << model_name(m);
    const double K = std::sqrt(9.81 * t.density_difference() / (3 * 0.07));
    EXPECT_NEAR(fm.K / K, 1.0, 1e-7);
  }
}

}  // namespace
}  // namespace fingering::theory
