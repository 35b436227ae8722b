// Koch-Hill drag against the worked numbers of docs (reference-formulas.md), its two branches
// against each other, the fixed bed against Ergun, and U_mf of the paper's two species.
#include "fingering/coupling/drag.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace fingering::coupling {
namespace {

constexpr double kRho = 1.2, kMu = 1.8e-5;

TEST(KochHill, WorkedNumbersOfThePapersLightParticles) {
  // phi = 0.6, eps = 0.4, d = 1.7 mm, U = 0.5 m/s: interstitial slip U / eps.
  const KochHill k = koch_hill(1.7e-3, 0.4, 0.5 / 0.4, kRho, kMu);
  EXPECT_NEAR(k.reynolds, 56.67, 0.01);
  EXPECT_NEAR(k.F0, 93.75, 1e-9);
  EXPECT_NEAR(k.F3, 2.46, 0.005);
  EXPECT_NEAR(k.F, 65.4, 0.05);
  // beta by hand: 18 nu rho eps F / d^2.
  EXPECT_NEAR(k.beta, 18.0 * 1.5e-5 * 1.2 * 0.4 * k.F / (1.7e-3 * 1.7e-3), 1e-9 * k.beta);
  EXPECT_NEAR(
      k.coefficient, std::acos(-1.0) / 6.0 * std::pow(1.7e-3, 3) * k.beta, 1e-12 * k.coefficient);
  const double dp = fixed_bed_pressure_gradient(1.7e-3, 0.4, 0.5, kRho, kMu);
  EXPECT_NEAR(dp, 5.50e3, 10.0);
  const double ergun = ergun_pressure_gradient(1.7e-3, 0.4, 0.5, kRho, kMu);
  EXPECT_NEAR(ergun, 5.52e3, 10.0);
  EXPECT_NEAR(dp / ergun, 1.0, 0.01);
  // The drag carries ~37 % of the bed's buoyant weight phi (rho_p - rho_f) g = 14.7 kPa/m.
  EXPECT_NEAR(dp / (0.6 * (2500.0 - 1.2) * 9.81), 0.37, 0.01);
}

TEST(KochHill, DiluteAndDenseBranchesNearlyMeetAtPhi04) {
  // F0's two branches are separate fits; at phi = 0.4 they agree within ~1 %, which catches a
  // mistyped coefficient in either.
  const KochHill dilute = koch_hill(1e-3, 0.6 + 1e-12, 0.0, kRho, kMu);
  const KochHill dense = koch_hill(1e-3, 0.6 - 1e-12, 0.0, kRho, kMu);
  EXPECT_NEAR(dilute.F0 / dense.F0, 1.0, 0.015);
  EXPECT_NE(dilute.F0, dense.F0);
}

TEST(KochHill, DiluteLimitIsStokesAndModelBDividesByEps) {
  // phi -> 0, Re -> 0: F0 -> 1, F -> 1, K -> 3 pi mu d (Stokes).
  const KochHill k = koch_hill(1e-3, 1.0, 0.0, kRho, kMu);
  EXPECT_NEAR(k.F, 1.0, 1e-6);
  EXPECT_NEAR(k.coefficient, 3.0 * std::acos(-1.0) * kMu * 1e-3, 1e-6 * k.coefficient);
  const KochHill a = koch_hill(1e-3, 0.5, 0.3, kRho, kMu, DragModel::kA);
  const KochHill b = koch_hill(1e-3, 0.5, 0.3, kRho, kMu, DragModel::kB);
  EXPECT_NEAR(b.coefficient, a.coefficient / 0.5, 1e-12 * b.coefficient);
}

TEST(KochHill, MinimumFluidisationOfThePapersSpecies) {
  const double light = minimum_fluidisation_velocity(1.70e-3, 2500.0, 0.4, kRho, kMu);
  const double heavy = minimum_fluidisation_velocity(1.16e-3, 6000.0, 0.4, kRho, kMu);
  const double light_wy = wen_yu_minimum_fluidisation_velocity(1.70e-3, 2500.0, kRho, kMu);
  const double heavy_wy = wen_yu_minimum_fluidisation_velocity(1.16e-3, 6000.0, kRho, kMu);
  std::printf(
      "U_mf Koch-Hill (eps 0.4): light %.4f m/s, heavy %.4f m/s; Wen-Yu: light %.4f, heavy %.4f\n",
      light,
      heavy,
      light_wy,
      heavy_wy);
  EXPECT_NEAR(light, 0.96, 0.005);
  EXPECT_NEAR(heavy, 1.18, 0.005);
  EXPECT_NEAR(light_wy, 0.93, 0.005);
  EXPECT_NEAR(heavy_wy, 1.15, 0.005);
  // At U_mf the fixed-bed pressure gradient carries the buoyant weight.
  EXPECT_NEAR(fixed_bed_pressure_gradient(1.70e-3, 0.4, light, kRho, kMu),
              0.6 * (2500.0 - kRho) * 9.81,
              1e-6);
  // The paper's U = 1.13 m/s lies between them.
  EXPECT_LT(light, 1.13);
  EXPECT_GT(heavy, 1.13);
}

}  // namespace
}  // namespace fingering::coupling
