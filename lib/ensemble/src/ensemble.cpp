// Replicates combined: the statistics of ensemble.hpp.
#include "fingering/ensemble/ensemble.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace fingering::ensemble {
namespace {

// Q(a, x) = Gamma(a, x) / Gamma(a): the series for P below x < a + 1, Lentz's continued
// fraction for Q above (Numerical Recipes 6.2); both converge to 1e-15 in < 200 terms for the
// degrees of freedom replicates have.
double gamma_q(double a, double x) {
  if (x <= 0.0) return 1.0;
  const double log_prefactor = -x + a * std::log(x) - std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a;
    double sum = term;
    for (int i = 1; i < 1000; ++i) {
      term *= x / (a + i);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-16) break;
    }
    return 1.0 - sum * std::exp(log_prefactor);
  }
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return std::exp(log_prefactor) * h;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

}  // namespace

Spread spread_of(const std::vector<double>& values) {
  Spread s;
  s.count = values.size();
  if (values.empty()) return s;
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  if (values.size() < 2) return s;
  double ss = 0.0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / static_cast<double>(values.size() - 1));
  s.se = s.sd / std::sqrt(static_cast<double>(values.size()));
  s.t95 = student_t95(values.size() - 1);
  s.half_width_95 = s.t95 * s.se;
  return s;
}

double student_t95(std::size_t dof) {
  if (dof == 0) return kNaN;
  return gsl_cdf_tdist_Pinv(0.975, static_cast<double>(dof));
}

double chi2_p_value(double chi2, std::size_t dof) {
  if (dof == 0 || !(chi2 >= 0.0) || !std::isfinite(chi2)) return kNaN;
  return std::clamp(gamma_q(0.5 * static_cast<double>(dof), 0.5 * chi2), 0.0, 1.0);
}

Ensemble combine(const std::vector<Replicate>& replicates, double alpha) {
  Ensemble e;
  e.replicates = replicates.size();
  e.alpha = alpha;
  std::vector<double> n, k, lambda, onset, resolution;
  double weight_sum = 0.0, weighted = 0.0;
  bool all_weighted = true;
  for (const Replicate& r : replicates) {
    if (!r.grew || !std::isfinite(r.n_per_s) || !(r.k_c_per_m > 0.0)) {
      e.without_growth.push_back(r.name);
      continue;
    }
    n.push_back(r.n_per_s);
    k.push_back(r.k_c_per_m);
    lambda.push_back(1.0 / r.k_c_per_m);
    if (std::isfinite(r.onset_s)) onset.push_back(r.onset_s);
    if (r.mode_spacing_per_m > 0.0) {
      resolution.push_back(r.mode_spacing_per_m / (r.k_c_per_m * r.k_c_per_m) / std::sqrt(12.0));
    }
    if (r.n_stderr_per_s > 0.0 && std::isfinite(r.n_stderr_per_s)) {
      const double w = 1.0 / (r.n_stderr_per_s * r.n_stderr_per_s);
      weight_sum += w;
      weighted += w * r.n_per_s;
    } else {
      all_weighted = false;
    }
  }
  e.n = spread_of(n);
  e.k_c = spread_of(k);
  e.lambda_c = spread_of(lambda);
  e.onset = spread_of(onset);
  if (!resolution.empty()) e.lambda_c_resolution_m = spread_of(resolution).mean;
  e.lambda_c_error_m = std::hypot(e.lambda_c.se, e.lambda_c_resolution_m);

  std::vector<double> sorted = k;
  std::sort(sorted.begin(), sorted.end());
  for (double v : sorted) {
    if (!e.k_c_distribution.empty() &&
        std::abs(v - e.k_c_distribution.back().k_per_m) <= 1e-9 * v) {
      ++e.k_c_distribution.back().count;
    } else {
      e.k_c_distribution.push_back({v, 1});
    }
  }

  if (n.size() >= 2 && all_weighted) {
    e.n_weighted_mean_per_s = weighted / weight_sum;
    e.n_weighted_stderr_per_s = 1.0 / std::sqrt(weight_sum);
    double chi2 = 0.0;
    for (const Replicate& r : replicates) {
      if (!r.grew || !std::isfinite(r.n_per_s) || !(r.k_c_per_m > 0.0)) continue;
      const double d = (r.n_per_s - e.n_weighted_mean_per_s) / r.n_stderr_per_s;
      chi2 += d * d;
    }
    e.chi2 = chi2;
    e.dof = n.size() - 1;
    e.chi2_reduced = chi2 / static_cast<double>(e.dof);
    e.p_value = chi2_p_value(chi2, e.dof);
    e.spread_exceeds_fit_errors = e.p_value < alpha;
  }

  if (n.size() < 2) {
    e.note = "fewer than 2 replicates in which a mode grew (" + std::to_string(n.size()) + " of " +
             std::to_string(replicates.size()) + "): no spread to measure";
  } else if (!all_weighted) {
    e.note = "a replicate has no fit error: the spread's s.e. only, no chi^2";
  } else if (e.spread_exceeds_fit_errors) {
    e.note = "the spread of n(k_c) exceeds the fit errors (chi^2/dof " + number(e.chi2_reduced) +
             ", p " + number(e.p_value) +
             "): realisations differ; quote the mean with the spread's s.e.";
  } else {
    e.note = "the spread of n(k_c) is what the fit errors explain (chi^2/dof " +
             number(e.chi2_reduced) + ", p " + number(e.p_value) + ")";
  }
  if (!e.without_growth.empty()) {
    e.note +=
        "; no mode grew in " + std::to_string(e.without_growth.size()) + " replicate(s), left out";
  }
  return e;
}

}  // namespace fingering::ensemble
