// μ(I) rheology, yield stress and the yield parameter (Eqs. 13–18).
#include "fingering/theory/rheology.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "fingering/core/error.hpp"
#include "fingering/testing/input_error.hpp"

namespace fingering::theory {
namespace {

TEST(Rheology, InertialNumber) {
  // Eq. (13) by hand: γ̇ = 2 1/s, d = 1.16 mm, P = 500 Pa, ρ_p = 6000 kg/m³.
  EXPECT_NEAR(inertial_number(2.0, 1.16e-3, 500.0, 6000.0),
              2.0 * 1.16e-3 / std::sqrt(500.0 / 6000.0),
              1e-15);
  EXPECT_EQ(inertial_number(0.0, 1e-3, 1.0, 1.0), 0.0);
  EXPECT_INPUT_ERROR(inertial_number(1.0, 1e-3, 0.0, 1.0),
                     "pressure = 0: expected a pressure > 0 Pa");
}

TEST(Rheology, FrictionLawLimits) {
  const MuIParams p;  // 0.38, 0.64, 0.279
  EXPECT_DOUBLE_EQ(mu_of_I(0.0, p), 0.38);
  EXPECT_NEAR(mu_of_I(0.279, p), 0.5 * (0.38 + 0.64), 1e-15);  // I = I_0: half way
  EXPECT_NEAR(mu_of_I(1e9, p), 0.64, 1e-9);
  EXPECT_NEAR(mu_of_I(0.1, p), 0.38 + 0.26 / (0.279 / 0.1 + 1), 1e-15);  // Eq. (15) as printed
  EXPECT_NEAR(shear_stress(0.1, 200.0, p), 200.0 * mu_of_I(0.1, p), 1e-12);
  EXPECT_INPUT_ERROR(mu_of_I(-0.1, p), "I = -0.1: expected an inertial number >= 0");
  EXPECT_INPUT_ERROR(mu_of_I(0.1, MuIParams{0.5, 0.4, 0.279}),
                     "mu_2 = 0.4: expected a value >= mu_s");
}

TEST(Rheology, YieldParameterAndCriticalPressure) {
  const Bed bed;                           // 6000/2500, φ 0.6, g 9.81
  const double tau = yield_stress(300.0);  // μ_s = 0.38
  EXPECT_DOUBLE_EQ(tau, 114.0);
  const double Y = yield_parameter(bed, 66.7e-3, tau);
  EXPECT_NEAR(Y, 3500.0 * 0.6 * 9.81 * 66.7e-3 / 114.0, 1e-12);
  // Critical pressure: Y(P_c) = Y_c.
  const double Pc = critical_pressure(bed, 66.7e-3, 15.7);
  EXPECT_NEAR(yield_parameter(bed, 66.7e-3, yield_stress(Pc)), 15.7, 1e-12);
  EXPECT_NEAR(Pc, 3500.0 * 0.6 * 9.81 * 66.7e-3 / (0.38 * 15.7), 1e-9);
  EXPECT_INPUT_ERROR(yield_parameter(bed, 0.0, tau), "lambda_c = 0: expected a wavelength > 0 m");
  EXPECT_INPUT_ERROR(critical_pressure(bed, 0.05, 0.0),
                     "Y_c = 0: expected a critical yield parameter > 0");
  Bed stable = bed;
  stable.rho_heavy = 1000;
  EXPECT_INPUT_ERROR(yield_parameter(stable, 0.05, tau),
                     "rho_heavy = 1000 <= rho_light = 2500 kg/m^3: stable, no mode grows (the "
                     "upper layer must be the denser one)");
}

}  // namespace
}  // namespace fingering::theory

namespace fingering::theory {
namespace {

TEST(YieldSeries, InterpolatesYAtTheOnsetAndComparesWithYc) {
  const Bed bed{};
  const std::vector<double> t = {0.0, 1.0, 2.0};
  const std::vector<double> P = {100.0, std::numeric_limits<double>::quiet_NaN(), 50.0};
  const double lambda = 0.0667;
  const YieldSeries y = yield_series(bed, t, P, lambda, 1.5, {});
  ASSERT_TRUE(y.available);
  EXPECT_TRUE(std::isnan(y.tau_y_pa[1]));
  EXPECT_TRUE(std::isnan(y.yield_parameter[1]));
  const double y0 = yield_parameter(bed, lambda, yield_stress(100.0));
  const double y2 = yield_parameter(bed, lambda, yield_stress(50.0));
  EXPECT_DOUBLE_EQ(y.yield_parameter[0], y0);
  EXPECT_DOUBLE_EQ(y.yield_parameter[2], y2);
  // The onset at 1.5 s lies between the snapshots that have Y (0 s and 2 s): 3/4 of the way.
  ASSERT_TRUE(y.yield_at_onset.has_value());
  EXPECT_DOUBLE_EQ(*y.yield_at_onset, 0.25 * y0 + 0.75 * y2);
  EXPECT_EQ(y.note,
            *y.yield_at_onset >= 15.7 - 1.98
                ? "consistent with Y_c (fingers grow once Y > Y_c)"
                : "below Y_c - error: growth below the critical value");
  // Before the first and after the last snapshot with Y: clamped.
  EXPECT_DOUBLE_EQ(*yield_series(bed, t, P, lambda, -1.0, {}).yield_at_onset, y0);
  EXPECT_DOUBLE_EQ(*yield_series(bed, t, P, lambda, 9.0, {}).yield_at_onset, y2);
}

TEST(YieldSeries, SaysWhyYIsMissing) {
  const Bed bed{};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const YieldSeries none = yield_series(bed, {0.0, 1.0}, {nan, nan}, 0.05, 0.5, {});
  EXPECT_FALSE(none.available);
  EXPECT_EQ(none.note, "no contact forces for any snapshot: no contact stress, no yield parameter");
  const YieldSeries no_lambda = yield_series(bed, {0.0, 1.0}, {10.0, 20.0}, 0.0, std::nullopt, {});
  EXPECT_FALSE(no_lambda.available);
  EXPECT_EQ(no_lambda.note, "no characteristic wavelength (no mode grew and none was given)");
  EXPECT_TRUE(std::isnan(no_lambda.yield_parameter[0]));
  EXPECT_DOUBLE_EQ(no_lambda.tau_y_pa[1], yield_stress(20.0));
  const YieldSeries no_onset = yield_series(bed, {0.0, 1.0}, {10.0, 20.0}, 0.05, std::nullopt, {});
  EXPECT_TRUE(no_onset.available);
  EXPECT_FALSE(no_onset.yield_at_onset);
  EXPECT_EQ(no_onset.note, "no onset (no mode grew); Y(t) reported against Y_c");
  EXPECT_INPUT_ERROR(yield_series(bed, {0.0}, {1.0, 2.0}, 0.05, 0.0, {}),
                     "yield series: 1 times for 2 pressures");
}

}  // namespace
}  // namespace fingering::theory
