#include "fingering/coupling/drag.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fingering/core/error.hpp"

namespace fingering::coupling {

namespace {
constexpr double kSmall = 1e-15;  // OpenFOAM's SMALL, as CFDEM clamps phi with it
}

KochHill koch_hill(double d, double eps, double slip, double rho, double mu, DragModel model) {
  FINGERING_ASSERT(d > 0.0 && eps > 0.0 && eps <= 1.0 && slip >= 0.0 && rho > 0.0 && mu > 0.0,
                   "koch_hill needs d > 0, 0 < eps <= 1, slip >= 0, rho > 0, mu > 0");
  KochHill k;
  const double nu = mu / rho;
  const double phi = std::max(kSmall, std::min(1.0 - kSmall, 1.0 - eps));
  k.solid_fraction = phi;
  k.reynolds = d * eps * slip / nu;
  if (phi < 0.4) {
    k.F0 = (1.0 + 3.0 * std::sqrt(phi / 2.0) + 135.0 / 64.0 * phi * std::log(phi) + 16.14 * phi) /
           (1.0 + 0.681 * phi - 8.48 * phi * phi + 8.16 * phi * phi * phi);
  } else {
    k.F0 = 10.0 * phi / (eps * eps * eps);
  }
  const double eps2 = eps * eps;
  k.F3 = 0.0673 + 0.212 * phi + 0.0232 / (eps2 * eps2 * eps);  // eps^5 without pow
  k.F = eps * (k.F0 + 0.5 * k.F3 * k.reynolds);
  k.beta = 18.0 * nu * rho / (d * d) * eps * k.F;
  const double volume = std::numbers::pi / 6.0 * d * d * d;
  k.coefficient = volume * k.beta;
  if (model == DragModel::kB) k.coefficient /= eps;
  return k;
}

double fixed_bed_pressure_gradient(double d, double eps, double U, double rho, double mu) {
  const KochHill k = koch_hill(d, eps, U / eps, rho, mu);
  return (1.0 - eps) * k.beta * U / (eps * eps);
}

double ergun_pressure_gradient(double d, double eps, double U, double rho, double mu) {
  const double phi = 1.0 - eps, e3 = eps * eps * eps;
  return 150.0 * mu * U * phi * phi / (e3 * d * d) + 1.75 * rho * U * U * phi / (e3 * d);
}

double minimum_fluidisation_velocity(
    double d, double rho_p, double eps, double rho, double mu, double g) {
  FINGERING_ASSERT(rho_p > rho && g > 0.0,
                   "fluidisation needs particles heavier than the gas and g > 0");
  const double weight = (1.0 - eps) * (rho_p - rho) * g;  // buoyant weight per bed volume, Pa/m
  auto excess = [&](double U) { return fixed_bed_pressure_gradient(d, eps, U, rho, mu) - weight; };
  double lo = 0.0, hi = 1e-3;
  while (excess(hi) < 0.0) {
    lo = hi;
    hi *= 2.0;
    FINGERING_ASSERT(hi < 1e6, "no minimum fluidisation velocity below 1e6 m/s");
  }
  while (hi - lo > 1e-12 * hi) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double wen_yu_minimum_fluidisation_velocity(
    double d, double rho_p, double rho, double mu, double g) {
  const double ar = d * d * d * rho * (rho_p - rho) * g / (mu * mu);
  const double re = std::sqrt(33.7 * 33.7 + 0.0408 * ar) - 33.7;
  return re * mu / (rho * d);
}

}  // namespace fingering::coupling
