#include "fingering/growth/dispersion_fit.hpp"

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>
#include <numbers>

#include "fingering/theory/dispersion.hpp"

namespace fingering::growth {
namespace {

double eq8_rate(const theory::Bed& bed, double eta_light, double ratio, double k_per_m) {
  const theory::Bed b = theory::with_viscosities(bed, ratio * eta_light, eta_light);
  return theory::growth_rate(theory::Model::kEq8, b, 2.0 * std::numbers::pi * k_per_m).n;
}

double chi2_at(const std::vector<DispersionPoint>& pts,
               const theory::Bed& bed,
               double eta_light,
               double ratio,
               double min_rel) {
  double chi2 = 0;
  for (const auto& p : pts) {
    const double sigma = std::max(p.n_stderr_per_s, min_rel * std::abs(p.n_per_s) + 1e-12);
    const double r = (p.n_per_s - eq8_rate(bed, eta_light, ratio, p.k_per_m)) / sigma;
    chi2 += r * r;
  }
  return chi2;
}

}  // namespace

std::vector<DispersionPoint> dispersion_data(const GrowthAnalysis& analysis) {
  std::vector<DispersionPoint> pts;
  // Only independent modes of the linear regime: a harmonic or a late burst is not a point of
  // the dispersion relation.
  for (std::size_t i = 0; i < analysis.modes.size(); ++i) {
    const auto& m = analysis.modes[i];
    if (analysis.independent(i)) pts.push_back({m.k_per_m, m.n_per_s, m.n_stderr_per_s});
  }
  std::sort(
      pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.k_per_m < b.k_per_m; });
  return pts;
}

EtaFit evaluate_eq8(const std::vector<DispersionPoint>& pts,
                    const theory::Bed& bed,
                    double eta_light,
                    double ratio,
                    double min_rel) {
  EtaFit f;
  f.ok = true;
  f.eta_light_pa_s = eta_light;
  f.eta_heavy_pa_s = ratio * eta_light;
  for (const auto& p : pts) {
    const double model = eq8_rate(bed, eta_light, ratio, p.k_per_m);
    f.model_n_per_s.push_back(model);
    f.residual_per_s.push_back(p.n_per_s - model);
  }
  f.chi2 = chi2_at(pts, bed, eta_light, ratio, min_rel);
  // Nothing is fitted here: every point is a degree of freedom.
  f.dof = pts.size();
  f.chi2_reduced = f.dof > 0 ? f.chi2 / static_cast<double>(f.dof) : 0.0;
  return f;
}

EtaFit fit_eta_eq8(const std::vector<DispersionPoint>& pts,
                   const theory::Bed& bed,
                   const EtaFitOptions& o) {
  EtaFit none;
  if (pts.empty()) {
    none.note = "no mode grew: nothing to fit";
    return none;
  }
  bed.validate_densities();
  const double lo = std::log10(o.eta_min_pa_s), hi = std::log10(o.eta_max_pa_s);
  auto objective = [&](double log_eta) {
    return chi2_at(pts, bed, std::pow(10.0, log_eta), o.eta_ratio, o.min_relative_error);
  };
  // n(k; η) falls monotonically with η at every k, but a weighted sum over k can still have a
  // shallow second minimum; a coarse scan first keeps the local optimiser in the right basin.
  constexpr int kScan = 101;
  double best_x = lo, best_v = objective(lo);
  for (int i = 1; i < kScan; ++i) {
    const double x = lo + (hi - lo) * i / (kScan - 1);
    const double v = objective(x);
    if (v < best_v) {
      best_v = v;
      best_x = x;
    }
  }
  const double step = (hi - lo) / (kScan - 1);
  nlopt::opt opt(nlopt::LN_BOBYQA, 1);
  opt.set_lower_bounds(std::max(lo, best_x - step));
  opt.set_upper_bounds(std::min(hi, best_x + step));
  opt.set_xtol_abs(1e-10);
  opt.set_maxeval(500);
  auto fun = [](unsigned, const double* x, double*, void* data) {
    return (*static_cast<decltype(objective)*>(data))(x[0]);
  };
  opt.set_min_objective(fun, &objective);
  std::vector<double> x = {best_x};
  double value = best_v;
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
    // Keep the scan's best point: NLopt throws on round-off limited stops.
    x[0] = best_x;
  }
  EtaFit f = evaluate_eq8(pts, bed, std::pow(10.0, x[0]), o.eta_ratio, o.min_relative_error);
  f.dof = pts.size() - 1;  // one parameter fitted
  f.chi2_reduced = f.dof > 0 ? f.chi2 / static_cast<double>(f.dof) : 0.0;
  {
    // Curvature of chi2 in u = ln(eta) by a central difference: var(u) = 2 / chi2''.
    const double u = x[0] * std::log(10.0), h = 1e-3;
    auto chi2_u = [&](double uu) {
      return chi2_at(pts, bed, std::exp(uu), o.eta_ratio, o.min_relative_error);
    };
    const double curv = (chi2_u(u + h) - 2 * chi2_u(u) + chi2_u(u - h)) / (h * h);
    if (curv > 0) {
      const double scale = std::max(1.0, f.dof > 0 ? f.chi2_reduced : 1.0);
      f.eta_stderr_pa_s = f.eta_light_pa_s * std::sqrt(2.0 / curv * scale);
    }
  }
  if (x[0] <= lo + 1e-6 || x[0] >= hi - 1e-6) {
    f.note = "fitted viscosity is at the search bound " + std::to_string(std::pow(10.0, x[0])) +
             " Pa s: Eq. (8) cannot match these rates";
  }
  return f;
}

}  // namespace fingering::growth
