// Viscosity from the wavelength (Eq. 12 and through Eq. 8), the correlation of ref. [26], and
// the numbers the paper's inputs give.
#include "fingering/theory/viscosity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fingering/core/error.hpp"
#include "fingering/testing/input_error.hpp"
#include "fingering/theory/dispersion.hpp"
#include "fingering/theory/fastest_mode.hpp"

namespace fingering::theory {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Viscosity, Eq12AtThePapersWavelength) {
  // λ_c = 66.7 mm, φ 0.6, ρ 6000/2500, g 9.81: Eq. (12) gives 1.982 Pa·s (the paper: 1.95).
  const ViscosityPair v = eta_from_lambda_eq12(Bed{}, 66.7e-3);
  EXPECT_NEAR(v.eta_heavy, 1.982, 0.001);
  EXPECT_EQ(v.eta_heavy, v.eta_light);
  // Independent evaluation of the inverse of Eq. (12).
  const double r = 66.7e-3 / (2 * kPi);
  const double sum = std::sqrt(r * r * r * 0.36 * (6000.0 * 6000.0 - 2500.0 * 2500.0) * 9.81 / 8);
  EXPECT_NEAR(v.mean(), sum / 2, 1e-14 * sum);
  // Round trip and ratio split: the sum is what Eq. (12) fixes.
  EXPECT_NEAR(lambda_from_eta_eq12(with_viscosity(Bed{}, v.eta_heavy)), 66.7e-3, 1e-15);
  const ViscosityPair w = eta_from_lambda_eq12(Bed{}, 66.7e-3, 3.0);
  EXPECT_NEAR(w.eta_heavy / w.eta_light, 3.0, 1e-14);
  EXPECT_NEAR(w.eta_heavy + w.eta_light, sum, 1e-14 * sum);
}

TEST(Viscosity, Eq8AtThePapersViscosityIsSeveralTimesTheMeasuredRate) {
  // paper-notes: with η from Eq. (12), Eq. (8) at k_c gives n several times the measured
  // 1.67 1/s. The toolkit must show it (no fudge).
  const ViscosityPair v = eta_from_lambda_eq12(Bed{}, 66.7e-3);
  const Bed b = with_viscosity(Bed{}, v.eta_heavy);
  const double n = growth_rate(Model::kEq8, b, 2 * kPi / 66.7e-3).n;
  EXPECT_GT(n, 3 * 1.67);
  EXPECT_NEAR(n, 12.4, 0.1);
}

TEST(Viscosity, InverseThroughEq8PutsTheMaximumAtKc) {
  for (double ratio : {1.0, 0.25, 4.0}) {
    const double K_c = 2 * kPi / 66.7e-3;
    const ViscosityPair v = eta_from_kc_eq8(Bed{}, K_c, ratio);
    EXPECT_NEAR(v.eta_heavy / v.eta_light, ratio, 1e-12);
    const FastestMode fm =
        fastest_mode(Model::kEq8, with_viscosities(Bed{}, v.eta_heavy, v.eta_light));
    ASSERT_TRUE(fm.found());
    EXPECT_NEAR(fm.K / K_c, 1.0, 1e-7) << ratio;
    // Independent check through the exact scaling K_max ∝ η^(−2/3): from any trial η₀,
    // η = η₀ (K_max(η₀)/K_c)^(3/2).
    const double eta0 = 1.0;
    const FastestMode f0 = fastest_mode(Model::kEq8, with_viscosities(Bed{}, ratio * eta0, eta0));
    const double predicted = eta0 * std::pow(f0.K / K_c, 1.5);
    EXPECT_NEAR(v.eta_light / predicted, 1.0, 1e-6) << ratio;
  }
  // Eq. (10) overestimates n most at small K (viscosity matters less there than it assumes), so
  // its maximum lies at a smaller K than Eq. (8)'s; matching k_c with Eq. (8) needs a larger η.
  const double K_c = 2 * kPi / 66.7e-3;
  const Bed b12 = with_viscosity(Bed{}, eta_from_lambda_eq12(Bed{}, 66.7e-3).mean());
  EXPECT_GT(fastest_mode(Model::kEq8, b12).K, fastest_mode(Model::kEq10, b12).K);
  EXPECT_GT(eta_from_kc_eq8(Bed{}, K_c).mean(), eta_from_lambda_eq12(Bed{}, 66.7e-3).mean());
}

TEST(Viscosity, CorrelationOfRef26) {
  // η_air exp(k0 + k1 γ̇ + k2 φ) at γ̇ = 1.67 1/s, φ = 0.6: 1.25 Pa·s as printed.
  const double eta = eta_correlation(1.67, 0.6);
  EXPECT_NEAR(eta, 1.25, 0.005);
  EXPECT_NEAR(eta, 1.8e-5 * std::exp(2.0 - 1.78 * 1.67 + 20.20 * 0.6), 1e-14);
  EXPECT_LT(eta_correlation(3.0, 0.6), eta);  // shear thinning
  EXPECT_INPUT_ERROR(eta_correlation(-1.0, 0.6),
                     "shear_rate = -1: expected a finite shear rate >= 0 1/s");
  EXPECT_INPUT_ERROR(eta_correlation(1.0, 0.0), "phi = 0: expected a solid fraction in (0, 1]");
}

TEST(Viscosity, BadInput) {
  EXPECT_INPUT_ERROR(eta_from_lambda_eq12(Bed{}, 0.0),
                     "lambda_c = 0: expected a finite value > 0 m");
  EXPECT_INPUT_ERROR(eta_from_lambda_eq12(Bed{}, 0.05, -1.0),
                     "eta_ratio = -1: expected a finite value > 0");
  EXPECT_INPUT_ERROR(eta_from_kc_eq8(Bed{}, -1.0), "K_c = -1: expected a finite value > 0 rad/m");
  EXPECT_INPUT_ERROR(lambda_from_eta_eq12(with_viscosity(Bed{}, 0.0)),
                     "eta_heavy + eta_light = 0: expected a finite value > 0 Pa s");
  try {
    eta_from_lambda_eq12(Bed{}, std::nan(""));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "lambda_c = nan: expected a finite value > 0 m");
  }
}

}  // namespace
}  // namespace fingering::theory
