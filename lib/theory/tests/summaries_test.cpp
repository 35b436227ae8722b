// The bundles `fingering theory` prints (summaries.hpp), against the paper's numbers and against
// the formulas they bundle, evaluated here by hand.
#include "fingering/theory/summaries.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fingering/core/units.hpp"
#include "fingering/testing/input_error.hpp"
#include "fingering/theory/rheology.hpp"

namespace fingering::theory {
namespace {

TEST(Summaries, ViscosityFromThePapersWavelength) {
  // Section 3: lambda_c = 66.7 mm with the paper's bed gives eta = 1.98 Pa s by Eq. (12).
  const ViscosityEstimate e = estimate_viscosity(Bed{}, 66.7e-3, 1.0, "lambda 66.7 mm");
  EXPECT_NEAR(e.eq12.mean(), 1.982, 0.001);
  EXPECT_DOUBLE_EQ(e.K_c, 2.0 * units::kPi / 66.7e-3);
  // Eq. (12) holds for the sum eta_H + eta_L: a ratio 3 splits the same sum 3:1.
  const ViscosityEstimate r = estimate_viscosity(Bed{}, 66.7e-3, 3.0, "ratio 3");
  EXPECT_NEAR(r.eq12.eta_heavy / r.eq12.eta_light, 3.0, 1e-12);
  EXPECT_NEAR(r.eq12.eta_heavy + r.eq12.eta_light, 2.0 * e.eq12.mean(), 1e-9);
  // The rates are those of the models at K_c with the stated viscosities.
  const Bed b12 = with_viscosities(Bed{}, e.eq12.eta_heavy, e.eq12.eta_light);
  EXPECT_DOUBLE_EQ(e.n_eq10, growth_rate(Model::kEq10, b12, e.K_c).n);
  EXPECT_DOUBLE_EQ(e.n_eq8, growth_rate(Model::kEq8, b12, e.K_c).n);
  // With the Eq. (8) viscosity, K_c is Eq. (8)'s fastest mode.
  const Bed b8 = with_viscosities(Bed{}, e.eq8.eta_heavy, e.eq8.eta_light);
  EXPECT_NEAR(fastest_mode(Model::kEq8, b8).K / e.K_c, 1.0, 1e-5);
  EXPECT_NEAR(e.n_eq8_eta8, fastest_mode(Model::kEq8, b8).n, 1e-6 * e.n_eq8_eta8);
}

TEST(Summaries, DispersionCurveIsTheModelAtEachWavenumber) {
  const Bed bed = with_viscosities(Bed{}, 1.98, 1.98);
  const std::vector<double> K{100.0, 200.0, 400.0};
  const DispersionCurve c = dispersion_curve(Model::kEq10, bed, K, "K");
  ASSERT_EQ(c.rates.size(), K.size());
  // The formulas themselves are checked in dispersion_test.cpp; the bundle must equal them.
  for (std::size_t i = 0; i < K.size(); ++i) {
    EXPECT_DOUBLE_EQ(c.rates[i].n, growth_rate(Model::kEq10, bed, K[i]).n);
  }
  EXPECT_TRUE(c.fastest.found());
  EXPECT_DOUBLE_EQ(c.fastest.K, fastest_mode(Model::kEq10, bed).K);
}

TEST(Summaries, YieldTestAndCriticalPressure) {
  // Eq. (17): tau_y = mu_s P; at the critical pressure, Y equals Y_c by construction.
  const YieldEstimate e = estimate_yield(Bed{}, 800.0, 66.7e-3, 0.38, 15.7, "P 800 Pa");
  EXPECT_DOUBLE_EQ(e.tau_y, 0.38 * 800.0);
  EXPECT_DOUBLE_EQ(e.Y, yield_parameter(Bed{}, 66.7e-3, e.tau_y));
  const double Y_at_Pc = yield_parameter(Bed{}, 66.7e-3, 0.38 * e.critical_pressure_pa);
  EXPECT_NEAR(Y_at_Pc, 15.7, 1e-9 * 15.7);
  // Y falls as P rises (tau_y grows): fingering is expected exactly below the critical pressure.
  EXPECT_EQ(e.fingering_expected(), e.pressure_pa < e.critical_pressure_pa);
  const YieldEstimate no_c = estimate_yield(Bed{}, 800.0, 66.7e-3, 0.38, {}, "P 800 Pa");
  EXPECT_FALSE(no_c.Y_c.has_value());
  EXPECT_EQ(no_c.critical_pressure_pa, 0.0);
  EXPECT_FALSE(no_c.fingering_expected());
  // Bad input is the formulas' own error (named by the library), not a NaN.
  EXPECT_INPUT_ERROR(estimate_yield(Bed{}, -1.0, 66.7e-3, 0.38, {}, "P -1 Pa"),
                     "pressure = -1: expected a pressure > 0 Pa");
}

}  // namespace
}  // namespace fingering::theory
