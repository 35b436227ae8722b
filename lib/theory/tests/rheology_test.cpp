// μ(I) rheology, yield stress and the yield parameter (Eqs. 13–18).
#include <gtest/gtest.h>

#include <cmath>

#include "fingering/core/error.hpp"
#include "fingering/theory/rheology.hpp"

namespace fingering::theory {
namespace {

TEST(Rheology, InertialNumber) {
  // Eq. (13) by hand: γ̇ = 2 1/s, d = 1.16 mm, P = 500 Pa, ρ_p = 6000 kg/m³.
  EXPECT_NEAR(inertial_number(2.0, 1.16e-3, 500.0, 6000.0), 2.0 * 1.16e-3 / std::sqrt(500.0 / 6000.0),
              1e-15);
  EXPECT_EQ(inertial_number(0.0, 1e-3, 1.0, 1.0), 0.0);
  EXPECT_THROW(inertial_number(1.0, 1e-3, 0.0, 1.0), InputError);
}

TEST(Rheology, FrictionLawLimits) {
  const MuIParams p;  // 0.38, 0.64, 0.279
  EXPECT_DOUBLE_EQ(mu_of_I(0.0, p), 0.38);
  EXPECT_NEAR(mu_of_I(0.279, p), 0.5 * (0.38 + 0.64), 1e-15);  // I = I_0: half way
  EXPECT_NEAR(mu_of_I(1e9, p), 0.64, 1e-9);
  EXPECT_NEAR(mu_of_I(0.1, p), 0.38 + 0.26 / (0.279 / 0.1 + 1), 1e-15);  // Eq. (15) as printed
  EXPECT_NEAR(shear_stress(0.1, 200.0, p), 200.0 * mu_of_I(0.1, p), 1e-12);
  EXPECT_THROW(mu_of_I(-0.1, p), InputError);
  EXPECT_THROW(mu_of_I(0.1, MuIParams{0.5, 0.4, 0.279}), InputError);
}

TEST(Rheology, YieldParameterAndCriticalPressure) {
  const Bed bed;  // 6000/2500, φ 0.6, g 9.81
  const double tau = yield_stress(300.0);  // μ_s = 0.38
  EXPECT_DOUBLE_EQ(tau, 114.0);
  const double Y = yield_parameter(bed, 66.7e-3, tau);
  EXPECT_NEAR(Y, 3500.0 * 0.6 * 9.81 * 66.7e-3 / 114.0, 1e-12);
  // Critical pressure: Y(P_c) = Y_c.
  const double Pc = critical_pressure(bed, 66.7e-3, 15.7);
  EXPECT_NEAR(yield_parameter(bed, 66.7e-3, yield_stress(Pc)), 15.7, 1e-12);
  EXPECT_NEAR(Pc, 3500.0 * 0.6 * 9.81 * 66.7e-3 / (0.38 * 15.7), 1e-9);
  EXPECT_THROW(yield_parameter(bed, 0.0, tau), InputError);
  EXPECT_THROW(critical_pressure(bed, 0.05, 0.0), InputError);
  Bed stable = bed;
  stable.rho_heavy = 1000;
  EXPECT_THROW(yield_parameter(stable, 0.05, tau), InputError);
}

}  // namespace
}  // namespace fingering::theory
