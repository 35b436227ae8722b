#include "fingering/theory/viscosity.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "dispersion_detail.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/units.hpp"
#include "fingering/theory/fastest_mode.hpp"
#include "solvers.hpp"

namespace fingering::theory {
namespace {

void require_positive(double v, const char* what, const char* unit) {
  if (!(std::isfinite(v) && v > 0)) {
    std::ostringstream msg;
    msg << what << " = " << v << ": expected a finite value > 0" << unit;
    throw InputError(msg.str());
  }
}

// The two viscosities with η_H + η_L = sum and η_H/η_L = ratio.
ViscosityPair split(double sum, double ratio) {
  ViscosityPair v;
  v.eta_light = sum / (1.0 + ratio);
  v.eta_heavy = sum - v.eta_light;
  return v;
}

}  // namespace

double lambda_from_eta_eq12(const Bed& bed) {
  bed.validate();
  require_positive(bed.eta_sum(), "eta_heavy + eta_light", " Pa s");
  // Eq. (12); φ²(ρ_H² − ρ_L²) = S Δ with the φ-scaled densities.
  const double sum = bed.eta_sum();
  return 2.0 * units::kPi *
         std::cbrt(8.0 * sum * sum / (bed.density_sum() * bed.density_difference() * bed.g));
}

ViscosityPair eta_from_lambda_eq12(const Bed& bed, double lambda_c, double eta_ratio) {
  bed.validate_densities();
  require_positive(lambda_c, "lambda_c", " m");
  require_positive(eta_ratio, "eta_ratio", "");
  // Eq. (12) solved for η_H + η_L: (η_H+η_L)² = (λ_c/2π)³ φ²(ρ_H² − ρ_L²) g / 8.
  const double r = lambda_c / (2.0 * units::kPi);
  const double sum =
      std::sqrt(r * r * r * bed.density_sum() * bed.density_difference() * bed.g / 8.0);
  return split(sum, eta_ratio);
}

ViscosityPair eta_from_kc_eq8(const Bed& bed, double K_c, double eta_ratio) {
  bed.validate_densities();
  require_positive(K_c, "K_c", " rad/m");
  require_positive(eta_ratio, "eta_ratio", "");
  Bed b = bed;
  b.surface_tension = 0.0;
  int evaluations = 0;
  // g(s) = ln K_max(η_sum = e^s) − ln K_c, decreasing in s.
  auto g = [&](double s) {
    const ViscosityPair v = split(std::exp(s), eta_ratio);
    b.eta_heavy = v.eta_heavy;
    b.eta_light = v.eta_light;
    const FastestMode fm = fastest_mode(Model::kEq8, b);
    evaluations += fm.evaluations;
    FINGERING_ASSERT(fm.found(), "Eq. (8) with eta > 0 always has a maximum: " + fm.note);
    return std::log(fm.K) - std::log(K_c);
  };
  // Start from Eq. (12) and correct it with the K_max ∝ η^(−2/3) scaling, then bracket.
  const ViscosityPair v12 = eta_from_lambda_eq12(bed, 2.0 * units::kPi / K_c, eta_ratio);
  const double s12 = std::log(v12.eta_heavy + v12.eta_light);
  const double g12 = g(s12);
  const double s0 = s12 + 1.5 * g12;
  double lo = s0 - 0.05, hi = s0 + 0.05;
  double g_lo = g(lo), g_hi = g(hi);
  for (int i = 0; i < 60 && !(g_lo > 0 && g_hi < 0); ++i) {
    const double width = hi - lo;
    if (g_lo <= 0) {
      hi = lo;
      g_hi = g_lo;
      lo -= 2.0 * width;
      g_lo = g(lo);
    } else {
      lo = hi;
      g_lo = g_hi;
      hi += 2.0 * width;
      g_hi = g(hi);
    }
  }
  FINGERING_ASSERT(g_lo > 0 && g_hi < 0, "could not bracket eta for the Eq. (8) inversion");
  const auto res = detail::brent_root(g, lo, hi, g_lo, g_hi, 1e-9, 0.0, 100);
  ViscosityPair v = split(std::exp(res.x), eta_ratio);
  v.evaluations = evaluations;
  return v;
}

double eq11_kc(const Bed& bed, double n_at_kc) {
  bed.validate();
  require_positive(n_at_kc, "n(K_c)", " 1/s");
  require_positive(bed.eta_sum(), "eta_heavy + eta_light", " Pa s");
  return bed.density_difference() * bed.g / (4.0 * n_at_kc * bed.eta_sum());
}

double eq11_kc_as_printed(const Bed& bed, double n_at_kc) {
  bed.validate();
  require_positive(n_at_kc, "n(K_c)", " 1/s");
  require_positive(bed.eta_sum(), "eta_heavy + eta_light", " Pa s");
  return bed.density_sum() * bed.g / (4.0 * n_at_kc * bed.eta_sum());
}

double eta_correlation(double shear_rate, double phi, const ViscosityCorrelation& c) {
  if (!(std::isfinite(shear_rate) && shear_rate >= 0)) {
    std::ostringstream msg;
    msg << "shear_rate = " << shear_rate << ": expected a finite shear rate >= 0 1/s";
    throw InputError(msg.str());
  }
  if (!(std::isfinite(phi) && phi > 0 && phi <= 1)) {
    std::ostringstream msg;
    msg << "phi = " << phi << ": expected a solid fraction in (0, 1]";
    throw InputError(msg.str());
  }
  return c.eta_air * std::exp(c.k0 + c.k1 * shear_rate + c.k2 * phi);
}

}  // namespace fingering::theory
