#include "fingering/theory/rheology.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "fingering/core/error.hpp"

namespace fingering::theory {
namespace {

[[noreturn]] void fail(const char* what, double v, const char* expected) {
  std::ostringstream msg;
  msg << what << " = " << v << ": expected " << expected;
  throw InputError(msg.str());
}

void positive(double v, const char* what, const char* expected) {
  if (!(std::isfinite(v) && v > 0)) fail(what, v, expected);
}

void non_negative(double v, const char* what, const char* expected) {
  if (!(std::isfinite(v) && v >= 0)) fail(what, v, expected);
}

void check(const MuIParams& p) {
  positive(p.mu_s, "mu_s", "a friction coefficient > 0");
  if (!(std::isfinite(p.mu_2) && p.mu_2 >= p.mu_s)) fail("mu_2", p.mu_2, "a value >= mu_s");
  positive(p.I_0, "I_0", "an inertial-number scale > 0");
}

}  // namespace

double inertial_number(double shear_rate, double d, double pressure, double rho_p) {
  non_negative(shear_rate, "shear_rate", "a shear rate >= 0 1/s");
  positive(d, "d", "a particle diameter > 0 m");
  positive(pressure, "pressure", "a pressure > 0 Pa");
  positive(rho_p, "rho_p", "a particle density > 0 kg/m^3");
  return shear_rate * d / std::sqrt(pressure / rho_p);  // Eq. (13)
}

double mu_of_I(double I, const MuIParams& p) {
  check(p);
  non_negative(I, "I", "an inertial number >= 0");
  // Eq. (15), written as (μ_2 − μ_s) I/(I_0 + I) so that I = 0 needs no division by zero.
  return p.mu_s + (p.mu_2 - p.mu_s) * I / (p.I_0 + I);
}

double shear_stress(double I, double pressure, const MuIParams& p) {
  positive(pressure, "pressure", "a pressure > 0 Pa");
  return mu_of_I(I, p) * pressure;  // Eq. (14)
}

double yield_stress(double pressure, double mu_s) {
  positive(pressure, "pressure", "a pressure > 0 Pa");
  positive(mu_s, "mu_s", "a friction coefficient > 0");
  return mu_s * pressure;  // Eq. (17)
}

double yield_parameter(const Bed& bed, double lambda_c, double tau_y) {
  bed.validate_densities();
  positive(lambda_c, "lambda_c", "a wavelength > 0 m");
  positive(tau_y, "tau_y", "a yield stress > 0 Pa");
  return bed.density_difference() * bed.g * lambda_c / tau_y;  // Eq. (18)
}

double critical_pressure(const Bed& bed, double lambda_c, double Y_c, double mu_s) {
  bed.validate_densities();
  positive(lambda_c, "lambda_c", "a wavelength > 0 m");
  positive(Y_c, "Y_c", "a critical yield parameter > 0");
  positive(mu_s, "mu_s", "a friction coefficient > 0");
  // Eq. (18) with τ_y = μ_s P (Eq. 17) solved for P at Y = Y_c.
  return bed.density_difference() * bed.g * lambda_c / (mu_s * Y_c);
}

YieldSeries yield_series(const Bed& bed,
                         const std::vector<double>& time_s,
                         const std::vector<double>& pressure_pa,
                         double lambda_c_m,
                         std::optional<double> onset_s,
                         const YieldOptions& options) {
  if (time_s.size() != pressure_pa.size()) {
    throw InputError("yield series: " + std::to_string(time_s.size()) + " times for " +
                     std::to_string(pressure_pa.size()) + " pressures");
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  YieldSeries y;
  bool any_pressure = false;
  for (double p : pressure_pa) any_pressure = any_pressure || !std::isnan(p);
  if (!any_pressure) {
    y.note = "no contact forces for any snapshot: no contact stress, no yield parameter";
  } else if (!(lambda_c_m > 0)) {
    y.note = "no characteristic wavelength (no mode grew and none was given)";
  }
  y.available = any_pressure && lambda_c_m > 0;
  std::vector<double> ty, yy;  // the snapshots that have Y
  for (std::size_t i = 0; i < pressure_pa.size(); ++i) {
    const double p = pressure_pa[i];
    const double t = std::isnan(p) ? nan : yield_stress(p, options.mu_s);
    const double v =
        (!std::isnan(p) && y.available && t > 0) ? yield_parameter(bed, lambda_c_m, t) : nan;
    y.tau_y_pa.push_back(t);
    y.yield_parameter.push_back(v);
    if (std::isfinite(v)) {
      ty.push_back(time_s[i]);
      yy.push_back(v);
    }
  }
  if (!y.available) return y;
  if (!onset_s || yy.empty()) {
    y.note = "no onset (no mode grew); Y(t) reported against Y_c";
    return y;
  }
  const double ton = *onset_s;
  double v = yy.front();
  if (ton >= ty.back()) {
    v = yy.back();
  } else if (ton > ty.front()) {
    std::size_t i = 1;
    while (ty[i] < ton) ++i;
    const double w = (ton - ty[i - 1]) / (ty[i] - ty[i - 1]);
    v = (1 - w) * yy[i - 1] + w * yy[i];
  }
  y.yield_at_onset = v;
  y.note = v >= options.Y_c - options.Y_c_error
               ? "consistent with Y_c (fingers grow once Y > Y_c)"
               : "below Y_c - error: growth below the critical value";
  return y;
}

}  // namespace fingering::theory
