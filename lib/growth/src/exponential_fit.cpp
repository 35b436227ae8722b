#include "fingering/growth/exponential_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "fingering/core/error.hpp"
#include "fingering/growth/mode_fit_steps.hpp"

namespace fingering::growth {

const char* to_string(ModeStatus s) {
  switch (s) {
    case ModeStatus::kGrew:
      return "grew";
    case ModeStatus::kNoGrowth:
      return "no growth";
    case ModeStatus::kTooFewPoints:
      return "too few points";
  }
  return "?";
}

const char* fit_method_description() {
  return "GLS fit of A^2 - P2 = A0^2 exp(2 n t) with var proportional to A0^2 exp(2 n t) + P2/2 "
         "and AR(1) plus white noise in time (correlation w rho^k, fitted to the lags 1-6 of the "
         "noise pooled over all modes, or the mode's own AR(1) estimate if larger), less its "
         "second-order bias; s.e. from the GLS covariance plus the propagated plateau and window "
         "errors (docs/theory.md)";
}

namespace steps {

using detail::Corr;
using detail::fit_gls;
using detail::Gls;
using detail::GlsInput;
using detail::lag1;
using detail::Line;
using detail::long_run_factor;
using detail::median_step;
using detail::unbiased_lag1;

LinearCut cut_linear(std::span<const double> t,
                     std::span<const double> a,
                     double k_per_m,
                     const FitOptions& o,
                     std::optional<double> linear_end_s) {
  const double limit = o.max_amplitude_per_wavelength / k_per_m;
  LinearCut cut{t.size(), false};
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (a[i] >= limit) {
      cut.end = i;
      cut.reached_nonlinear = true;
      break;
    }
    if (linear_end_s && t[i] >= *linear_end_s) {
      cut.end = i;
      break;
    }
  }
  return cut;
}

std::size_t hinge_breakpoint(std::span<const double> t,
                             std::span<const double> a,
                             std::size_t end,
                             std::size_t min_plateau,
                             std::size_t min_pts) {
  const double floor_a = std::numeric_limits<double>::min();
  std::vector<double> loga(end);
  for (std::size_t i = 0; i < end; ++i) loga[i] = std::log(std::max(a[i], floor_a));
  std::size_t best_b = 0;
  double best_sse = std::numeric_limits<double>::infinity();
  if (end < min_plateau + min_pts) return 0;
  // Prefix sums over [0, b) and suffix sums over [b, end): O(1) per breakpoint.
  std::vector<double> s1(end + 1, 0), s2(end + 1, 0), st(end + 1, 0), stt(end + 1, 0),
      sty(end + 1, 0);
  for (std::size_t i = 0; i < end; ++i) {
    s1[i + 1] = s1[i] + loga[i];
    s2[i + 1] = s2[i] + loga[i] * loga[i];
    st[i + 1] = st[i] + t[i];
    stt[i + 1] = stt[i] + t[i] * t[i];
    sty[i + 1] = sty[i] + t[i] * loga[i];
  }
  for (std::size_t b = min_plateau; b + min_pts <= end; ++b) {
    const auto nb = static_cast<double>(b), nl = static_cast<double>(end - b);
    double sse = s2[b] - s1[b] * s1[b] / nb;
    const double sy = s1[end] - s1[b], syy = s2[end] - s2[b], sx = st[end] - st[b],
                 sxx = stt[end] - stt[b], sxy = sty[end] - sty[b];
    const double vxx = sxx - sx * sx / nl, vxy = sxy - sx * sy / nl, vyy = syy - sy * sy / nl;
    sse += vxx > 0 ? vyy - vxy * vxy / vxx : vyy;
    if (sse < best_sse) {
      best_sse = sse;
      best_b = b;
    }
  }
  return best_b;
}

Plateau fit_plateau(std::span<const double> t,
                    std::span<const double> a,
                    std::size_t cut_end,
                    const FitOptions& o,
                    std::optional<NoiseCorrelation> noise_correlation) {
  const std::size_t N = t.size();
  const std::size_t min_pts = std::max<std::size_t>(o.min_points, 4);
  const std::size_t min_plateau = std::max<std::size_t>(o.min_plateau_points, 2);
  std::size_t best_b = hinge_breakpoint(t, a, cut_end, min_plateau, min_pts);
  if (best_b == 0) {
    // Too little left below 0.4 lambda for a plateau and a growth phase.
    best_b = std::min<std::size_t>(min_plateau, N);
  }
  // Plateau level P (mean A) and noise power P2 (mean A^2), with standard errors that allow for
  // correlated noise: the effective number of samples is b (1 - r) / (1 + r), r the lag-one
  // correlation of A^2 over the plateau.
  double plateau = 0, p2 = 0;
  std::vector<double> sq(best_b);
  for (std::size_t i = 0; i < best_b; ++i) {
    plateau += a[i];
    sq[i] = a[i] * a[i];
    p2 += sq[i];
  }
  const auto bd = static_cast<double>(best_b);
  plateau /= bd;
  p2 /= bd;
  double var_a = 0, var_sq = 0;
  std::vector<double> dev(best_b);
  for (std::size_t i = 0; i < best_b; ++i) {
    var_a += (a[i] - plateau) * (a[i] - plateau);
    var_sq += (sq[i] - p2) * (sq[i] - p2);
    dev[i] = sq[i] - p2;
  }
  var_a /= std::max(1.0, bd - 1);
  var_sq /= std::max(1.0, bd - 1);
  const double r_plateau = std::clamp(lag1(dev), 0.0, o.max_correlation);
  // The noise's own time correlation, seen before the growth: for Gaussian noise the lag-one
  // correlation of A^2 is rho^2. A^2 is detrended by a line first (the growing mode adds a rising
  // trend near the end of the plateau) and corrected for the short-series bias (1 + 3 r) / b.
  // The window's residuals alone estimate rho poorly (the GLS weights sit on its last few
  // e-folds); the fit uses the larger of the two.
  double rho_plateau = 0;
  if (best_b >= 8) {
    const Line trend = detail::fit_line(t.subspan(0, best_b), sq);
    std::vector<double> d(best_b);
    for (std::size_t i = 0; i < best_b; ++i) d[i] = sq[i] - (trend.intercept + trend.slope * t[i]);
    const double r2 = lag1(d);
    // A^2 has correlation rho^2 per step: invert for rho^2, then take the root.
    const double cap2 = o.max_correlation * o.max_correlation;
    rho_plateau = std::min(std::sqrt(unbiased_lag1(r2, best_b, cap2)), o.max_correlation);
  }
  // The noise model the fit starts from: the mode's own AR(1) estimate or the pooled one
  // (AR(1) plus white), whichever gives the larger long-run variance.
  Corr floor{rho_plateau, 1.0};
  double b_eff = std::max(1.0, bd * (1 - r_plateau) / (1 + r_plateau));
  if (noise_correlation) {
    const Corr pooled{std::min(noise_correlation->rho, o.max_correlation),
                      std::clamp(noise_correlation->correlated_fraction, 0.0, 1.0)};
    if (long_run_factor(pooled) > long_run_factor(floor)) floor = pooled;
    // The plateau's mean of A^2 under the pooled model (A^2 has correlations W phi^k, Eq. G3b):
    // var(mean) = var(A^2) / b^2 sum_ij C_ij; the smaller effective sample size is kept.
    const double W = pooled.w * pooled.w, phi = pooled.rho * pooled.rho;
    double sum = bd, pk = 1.0;
    for (std::size_t k = 1; k < best_b; ++k) {
      pk *= phi;
      sum += 2.0 * (bd - static_cast<double>(k)) * W * pk;
    }
    b_eff = std::max(1.0, std::min(b_eff, bd * bd / sum));
  }
  Plateau p;
  p.samples = best_b;
  p.level_m = plateau;
  p.level_stderr_m = std::sqrt(var_a / b_eff);
  p.power_m2 = p2;
  p.power_stderr_m2 = std::sqrt(var_sq / b_eff);
  p.end_s = t[std::min(best_b, N - 1)];
  p.floor = floor;
  return p;
}

std::size_t window_start(std::span<const double> a,
                         double factor,
                         double level,
                         std::size_t plateau_samples,
                         std::size_t last) {
  std::size_t i = last;
  while (i > plateau_samples && a[i - 1] > factor * level) --i;
  return i;
}

Window choose_window(std::span<const double> t,
                     std::span<const double> a,
                     const Plateau& p,
                     std::size_t cut_end,
                     const FitOptions& o) {
  Window w;
  w.user = o.window_start_s || o.window_end_s;
  if (!w.user) {
    w.begin = window_start(a, o.onset_factor, p.level_m, p.samples, cut_end);
    w.end = cut_end;
    return w;
  }
  const std::size_t N = t.size();
  const double ts = o.window_start_s.value_or(t.front());
  const double te = o.window_end_s.value_or(t.back());
  w.begin = N;
  w.end = 0;
  for (std::size_t i = 0; i < N; ++i) {
    if (t[i] >= ts && t[i] <= te) {
      w.begin = std::min(w.begin, i);
      w.end = std::max(w.end, i + 1);
    }
  }
  if (w.begin >= w.end) w.begin = w.end = 0;
  return w;
}

Growth fit_growth(std::span<const double> t,
                  std::span<const double> a,
                  const Plateau& p,
                  const Window& w,
                  std::size_t cut_end,
                  const FitOptions& o) {
  const double p2 = p.power_m2, p2_err = p.power_stderr_m2;
  const std::size_t min_pts = std::max<std::size_t>(o.min_points, 4);
  auto input = [&](std::size_t lo, std::size_t hi, double p2_sub) {
    GlsInput in;
    in.t = t.subspan(lo, hi - lo);
    in.a = a.subspan(lo, hi - lo);
    in.p2_sub = o.subtract_plateau ? p2_sub : 0.0;
    in.q = 0.5 * p2;
    in.dt = median_step(t.subspan(lo, hi - lo));
    return in;
  };
  Growth out;
  out.gls =
      fit_gls(input(w.begin, w.end, p2), o.max_correlation, std::nullopt, std::nullopt, p.floor);
  const Gls& e = out.gls;
  if (!e.ok || !(e.n > 0)) return out;
  // The plateau's noise power is itself an estimate: refit with P2 +- its standard error (at
  // the same rho) and propagate the change.
  if (o.subtract_plateau && p2_err > 0) {
    const auto from = std::make_pair(e.c, e.n);
    const Gls hi = fit_gls(input(w.begin, w.end, p2 + p2_err), o.max_correlation, e.corr, from);
    const Gls lo =
        fit_gls(input(w.begin, w.end, std::max(0.0, p2 - p2_err)), o.max_correlation, e.corr, from);
    if (hi.ok && lo.ok) out.n_plateau_err = 0.5 * std::abs(hi.n - lo.n);
  }
  // Alternative admissible windows, reported as a diagnostic of the window choice.
  if (!w.user) {
    const std::size_t alt[3][2] = {
        {window_start(a, o.onset_factor * 1.5, p.level_m, p.samples, cut_end), cut_end},
        {window_start(a, o.onset_factor / 1.5, p.level_m, p.samples, cut_end), cut_end},
        {w.begin, cut_end - 1}};
    for (const auto& aw : alt) {
      if (aw[1] <= aw[0] || aw[1] - aw[0] < min_pts) continue;
      const Gls g =
          fit_gls(input(aw[0], aw[1], p2), o.max_correlation, e.corr, std::make_pair(e.c, e.n));
      if (g.ok) out.window_spread = std::max(out.window_spread, std::abs(g.n - e.n));
    }
  }
  return out;
}

}  // namespace steps

ModeFit fit_mode(std::span<const double> t,
                 std::span<const double> a,
                 double k_per_m,
                 const FitOptions& o,
                 std::optional<double> linear_end_s,
                 std::optional<NoiseCorrelation> noise_correlation) {
  FINGERING_ASSERT(t.size() == a.size(), "time and amplitude series differ in length");
  FINGERING_ASSERT(k_per_m > 0, "wavenumber must be positive");
  ModeFit fit;
  fit.k_per_m = k_per_m;
  const std::size_t N = t.size();
  const std::size_t min_pts = std::max<std::size_t>(o.min_points, 4);
  const std::size_t min_plateau = std::max<std::size_t>(o.min_plateau_points, 2);
  if (N < min_plateau + min_pts) {
    fit.status = ModeStatus::kTooFewPoints;
    fit.note = "only " + std::to_string(N) + " samples; need at least " +
               std::to_string(min_plateau + min_pts);
    return fit;
  }
  // 1. The cut; 2. the plateau.
  const steps::LinearCut cut = steps::cut_linear(t, a, k_per_m, o, linear_end_s);
  fit.reached_nonlinear = cut.reached_nonlinear;
  const steps::Plateau p = steps::fit_plateau(t, a, cut.end, o, noise_correlation);
  fit.plateau_m = p.level_m;
  fit.plateau_stderr_m = p.level_stderr_m;
  fit.plateau_end_s = p.end_s;
  double max_a = 0;
  for (std::size_t i = 0; i < N; ++i) max_a = std::max(max_a, a[i]);
  if (!(p.level_m > 0) || max_a < o.min_growth_factor * p.level_m) {
    fit.status = ModeStatus::kNoGrowth;
    fit.note = "amplitude stays within " + std::to_string(o.min_growth_factor) + " x its plateau";
    return fit;
  }
  // 3. The window.
  const steps::Window w = steps::choose_window(t, a, p, cut.end, o);
  const std::size_t count = w.count();
  if (count < min_pts) {
    fit.status = ModeStatus::kTooFewPoints;
    fit.note = "fit window has " + std::to_string(count) + " samples below 0.4 lambda; need " +
               std::to_string(min_pts) + " (record faster, or start earlier)";
    if (count > 0) {
      fit.window_start_s = t[w.begin];
      fit.window_end_s = t[w.end - 1];
    }
    return fit;
  }
  // 4. The GLS fit with AR(1) noise.
  const steps::Growth g = steps::fit_growth(t, a, p, w, cut.end, o);
  const detail::Gls& e = g.gls;
  if (!e.ok || !(e.n > 0)) {
    fit.status = ModeStatus::kNoGrowth;
    fit.note = e.ok ? "fitted rate is not positive" : "exponential fit did not converge";
    return fit;
  }
  const auto tw = t.subspan(w.begin, count);
  fit.status = ModeStatus::kGrew;
  fit.n_per_s = e.n;
  fit.n_stderr_plateau_per_s = g.n_plateau_err;
  // The window choice: the spread over the alternative admissible windows, added in
  // quadrature (docs/theory.md: with time-correlated noise the fit on one window understates
  // how much the rate moves with the window, and the correlation estimate is biased low).
  fit.n_stderr_per_s =
      std::sqrt(e.var_n + g.n_plateau_err * g.n_plateau_err + g.window_spread * g.window_spread);
  fit.n_stderr_white_per_s = e.n_err_white;
  fit.n_bias_correction_per_s = e.bias_n;
  fit.noise_correlation = e.corr.rho;
  fit.noise_correlated_fraction = e.corr.w;
  fit.window_spread_per_s = g.window_spread;
  fit.a0_m = std::exp(e.c);
  fit.a0_stderr_m = fit.a0_m * std::sqrt(e.var_c);
  fit.window_start_s = tw.front();
  fit.window_end_s = tw.back();
  fit.window_points = count;
  fit.efolds = e.n * (tw.back() - tw.front());
  fit.plateau_power_m2 = p.power_m2;
  fit.plateau_power_stderr_m2 = p.power_stderr_m2;
  fit.ln_a0_n_cov = e.cov_cn;
  // 5. Onset: the plateau line meets the exponential; delta-method error from (c, n) and ln P.
  const steps::Onset on = steps::plateau_onset(p.level_m,
                                               std::pow(fit.plateau_stderr_m / p.level_m, 2),
                                               e.c,
                                               e.var_c,
                                               e.cov_cn,
                                               e.n,
                                               fit.n_stderr_per_s * fit.n_stderr_per_s);
  fit.plateau_signal_m = p.level_m;
  fit.onset_s = on.onset_s;
  fit.onset_stderr_s = on.stderr_s;
  const double p2_sub = o.subtract_plateau ? p.power_m2 : 0.0;
  double rms = 0;
  std::size_t used = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double y = a[w.begin + i] * a[w.begin + i] - p2_sub;
    if (!(y > 0)) continue;
    const double r = 0.5 * std::log(y) - (e.c + e.n * tw[i]);
    rms += r * r;
    ++used;
  }
  fit.rms_log_residual = used ? std::sqrt(rms / static_cast<double>(used)) : 0.0;
  if (e.n < o.min_significance * fit.n_stderr_per_s || fit.efolds < o.min_efolds) {
    fit.status = ModeStatus::kNoGrowth;
    char buf[200];
    std::snprintf(buf,
                  sizeof buf,
                  "rate %.3g +- %.2g 1/s over %.2g e-folds is not a clear exponential growth "
                  "(need %.3g s.e. and %.3g e-folds)",
                  e.n,
                  fit.n_stderr_per_s,
                  fit.efolds,
                  o.min_significance,
                  o.min_efolds);
    fit.note = buf;
  }
  return fit;
}

}  // namespace fingering::growth
