#include "fingering/theory/summaries.hpp"

#include <cmath>
#include <initializer_list>
#include <utility>

#include "fingering/core/error.hpp"
#include "fingering/core/units.hpp"
#include "fingering/theory/rheology.hpp"

namespace fingering::theory {
namespace {

void require_finite(std::initializer_list<std::pair<const char*, double>> values,
                    const std::string& inputs) {
  for (const auto& [name, v] : values) {
    if (!std::isfinite(v)) {
      throw InputError(std::string(name) + " is not finite for " + inputs +
                       " (the inputs are outside the range the formulas hold for)");
    }
  }
}

}  // namespace

ViscosityEstimate estimate_viscosity(const Bed& bed,
                                     double lambda_m,
                                     double eta_ratio,
                                     const std::string& inputs) {
  ViscosityEstimate e;
  e.lambda_m = lambda_m;
  e.K_c = 2.0 * units::kPi / lambda_m;
  e.eta_ratio = eta_ratio;
  e.eq12 = eta_from_lambda_eq12(bed, lambda_m, eta_ratio);
  e.eq8 = eta_from_kc_eq8(bed, e.K_c, eta_ratio);
  const Bed b12 = with_viscosities(bed, e.eq12.eta_heavy, e.eq12.eta_light);
  const Bed b8 = with_viscosities(bed, e.eq8.eta_heavy, e.eq8.eta_light);
  e.n_eq8 = growth_rate(Model::kEq8, b12, e.K_c).n;
  e.n_eq10 = growth_rate(Model::kEq10, b12, e.K_c).n;
  e.n_eq8_eta8 = growth_rate(Model::kEq8, b8, e.K_c).n;
  require_finite({{"eta_heavy", e.eq12.eta_heavy},
                  {"eta_light", e.eq12.eta_light},
                  {"eta_heavy (Eq. 8)", e.eq8.eta_heavy},
                  {"eta_light (Eq. 8)", e.eq8.eta_light},
                  {"n(k_c)", e.n_eq8},
                  {"n(k_c) (Eq. 10)", e.n_eq10},
                  {"n(k_c) (Eq. 8 eta)", e.n_eq8_eta8}},
                 inputs);
  return e;
}

DispersionCurve dispersion_curve(Model model,
                                 const Bed& bed,
                                 const std::vector<double>& K,
                                 const std::string& inputs) {
  DispersionCurve c;
  c.model = model;
  c.K = K;
  c.rates = growth_rates(model, bed, K);
  for (const auto& r : c.rates) require_finite({{"n(k)", r.n}}, inputs);
  c.fastest = fastest_mode(model, bed);
  return c;
}

YieldEstimate estimate_yield(const Bed& bed,
                             double pressure_pa,
                             double lambda_m,
                             double mu_s,
                             std::optional<double> Y_c,
                             const std::string& inputs) {
  YieldEstimate e;
  e.pressure_pa = pressure_pa;
  e.lambda_m = lambda_m;
  e.mu_s = mu_s;
  e.tau_y = yield_stress(pressure_pa, mu_s);      // Eq. (17)
  e.Y = yield_parameter(bed, lambda_m, e.tau_y);  // Eq. (18)
  e.Y_c = Y_c;
  if (Y_c) e.critical_pressure_pa = critical_pressure(bed, lambda_m, *Y_c, mu_s);
  require_finite(
      {{"tau_y", e.tau_y}, {"Y", e.Y}, {"the critical pressure", e.critical_pressure_pa}}, inputs);
  return e;
}

}  // namespace fingering::theory
