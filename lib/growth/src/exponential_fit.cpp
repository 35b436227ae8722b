#include "fingering/growth/exponential_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "fingering/core/error.hpp"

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

namespace {

struct Line {
  double intercept = 0, slope = 0, sse = 0;
};

Line fit_line(std::span<const double> x, std::span<const double> y) {
  const auto n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  Line l;
  const double d = n * sxx - sx * sx;
  l.slope = d != 0 ? (n * sxy - sx * sy) / d : 0.0;
  l.intercept = (sy - l.slope * sx) / n;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = y[i] - (l.intercept + l.slope * x[i]);
    l.sse += r * r;
  }
  return l;
}

// Generalised least squares of Y_i = A_i^2 - p2_sub against f_i = exp(2c + 2n t_i), parameters
// (c, n) = (ln A0, n) (fit_mode, step 4). Noise model: var(Y_i) = s^2 (f_i + q) with q = P2 / 2
// (additive noise on the mode's coefficient: Y - f = 2 S eps + eps^2 - P2), and the standardised
// residuals an AR(1) process in time with correlation rho per reference step dt, i.e.
// corr(e_i, e_j) = rho^{|t_i - t_j| / dt}. Whitened exactly (Prais-Winsten for uneven spacing),
// solved by Gauss-Newton with the variance weights refreshed each step (IRLS).
struct Gls {
  bool ok = false;
  double c = 0, n = 0;
  double var_c = 0, var_n = 0, cov_cn = 0;
  double rho = 0;
  double n_err_white = 0;
};

struct GlsInput {
  std::span<const double> t;
  std::span<const double> a;
  double p2_sub = 0;  // subtracted noise power (0: plain fit)
  double q = 0;       // variance floor P2 / 2
  double dt = 1;      // reference step for rho
};

// One GLS fit at fixed rho, starting from (c, n). Returns false when it cannot proceed.
bool gls_at(const GlsInput& in,
            double rho,
            double& c,
            double& n,
            double& s2,
            double cov[3],
            std::vector<double>* std_resid,
            double* reml = nullptr) {
  const std::size_t N = in.t.size();
  std::vector<double> e(N), j0(N), j1(N);
  auto whiten = [&](std::vector<double>& v) {
    double prev = v[0];
    for (std::size_t i = 1; i < N; ++i) {
      const double phi = rho > 0 ? std::pow(rho, (in.t[i] - in.t[i - 1]) / in.dt) : 0.0;
      const double cur = v[i];
      v[i] = (cur - phi * prev) / std::sqrt(1.0 - phi * phi);
      prev = cur;
    }
  };
  auto evaluate = [&](double cc, double nn) {
    double sse = 0;
    for (std::size_t i = 0; i < N; ++i) {
      const double f = std::exp(2 * cc + 2 * nn * in.t[i]);
      const double d = std::sqrt(f + in.q);
      const double y = in.a[i] * in.a[i] - in.p2_sub;
      e[i] = (y - f) / d;
      j0[i] = 2 * f / d;
      j1[i] = 2 * in.t[i] * f / d;
    }
    if (std_resid) *std_resid = e;
    whiten(e);
    whiten(j0);
    whiten(j1);
    for (double v : e) sse += v * v;
    return sse;
  };
  double sse = evaluate(c, n);
  for (int iter = 0; iter < 100; ++iter) {
    double a00 = 0, a01 = 0, a11 = 0, b0 = 0, b1 = 0;
    for (std::size_t i = 0; i < N; ++i) {
      a00 += j0[i] * j0[i];
      a01 += j0[i] * j1[i];
      a11 += j1[i] * j1[i];
      b0 += j0[i] * e[i];
      b1 += j1[i] * e[i];
    }
    const double det = a00 * a11 - a01 * a01;
    if (!(det > 0) || !std::isfinite(det)) return false;
    const double dc = (a11 * b0 - a01 * b1) / det, dn = (a00 * b1 - a01 * b0) / det;
    double step = 1.0, trial = 0;
    for (int h = 0; h < 30; ++h, step *= 0.5) {
      trial = evaluate(c + step * dc, n + step * dn);
      if (std::isfinite(trial) && trial <= sse * (1 + 1e-12)) break;
    }
    if (!std::isfinite(trial)) return false;
    c += step * dc;
    n += step * dn;
    const bool done = std::abs(step * dn) < 1e-11 * (1 + std::abs(n)) &&
                      std::abs(step * dc) < 1e-11 * (1 + std::abs(c));
    sse = trial;
    if (done) break;
  }
  sse = evaluate(c, n);
  double a00 = 0, a01 = 0, a11 = 0;
  for (std::size_t i = 0; i < N; ++i) {
    a00 += j0[i] * j0[i];
    a01 += j0[i] * j1[i];
    a11 += j1[i] * j1[i];
  }
  const double det = a00 * a11 - a01 * a01;
  if (!(det > 0)) return false;
  s2 = sse / static_cast<double>(N - 2);
  if (reml) {
    // Restricted log-likelihood of rho (up to a constant): the whitening's log-determinant,
    // the residual variance on N - 2 degrees of freedom, and the parameters' information.
    double logdet = 0;
    for (std::size_t i = 1; i < N; ++i) {
      const double phi = rho > 0 ? std::pow(rho, (in.t[i] - in.t[i - 1]) / in.dt) : 0.0;
      logdet += std::log(1.0 - phi * phi);
    }
    *reml = -0.5 * (static_cast<double>(N - 2) * std::log(s2) + logdet + std::log(det));
  }
  cov[0] = s2 * a11 / det;   // var c
  cov[1] = -s2 * a01 / det;  // cov c n
  cov[2] = s2 * a00 / det;   // var n
  return std::isfinite(c) && std::isfinite(n);
}

// Lag-one autocorrelation by index (the frames are near-evenly spaced; dt is their median step).
double lag1(const std::vector<double>& e) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    den += e[i] * e[i];
    if (i > 0) num += e[i] * e[i - 1];
  }
  return den > 0 ? num / den : 0.0;
}

// Expected lag-one autocorrelation (ratio of expectations) of an AR(1) series with correlation
// `rho` and N samples after a straight line is removed by least squares:
//   E[r] ~ tr(M L M R) / tr(M R),
// M = I - Q Q^T the residual projector (Q orthonormal basis of {1, i}), L the symmetric lag-one
// matrix (1/2 on both off-diagonals), R_ij = rho^|i-j|. O(N) via the AR recursion for R q. For
// a correlation time comparable to the series this is far from the first-order rho - (1 + 3 rho)/N,
// which is why the estimates below invert it exactly instead.
double expected_lag1(double rho, std::size_t N) {
  const auto n = static_cast<double>(N);
  std::vector<double> q0(N, 1.0 / std::sqrt(n)), q1(N);
  double mean = 0.5 * (n - 1), norm = 0;
  for (std::size_t i = 0; i < N; ++i) {
    q1[i] = static_cast<double>(i) - mean;
    norm += q1[i] * q1[i];
  }
  for (double& v : q1) v /= std::sqrt(norm);
  auto Rmul = [&](const std::vector<double>& q) {
    std::vector<double> f(N), b(N), out(N);
    for (std::size_t i = 0; i < N; ++i) f[i] = q[i] + (i ? rho * f[i - 1] : 0.0);
    for (std::size_t i = N; i-- > 0;) b[i] = q[i] + (i + 1 < N ? rho * b[i + 1] : 0.0);
    for (std::size_t i = 0; i < N; ++i) out[i] = f[i] + b[i] - q[i];
    return out;
  };
  auto Lmul = [&](const std::vector<double>& q) {
    std::vector<double> out(N, 0.0);
    for (std::size_t i = 0; i < N; ++i) {
      if (i > 0) out[i] += 0.5 * q[i - 1];
      if (i + 1 < N) out[i] += 0.5 * q[i + 1];
    }
    return out;
  };
  auto dot = [&](const std::vector<double>& a, const std::vector<double>& b) {
    double d = 0;
    for (std::size_t i = 0; i < N; ++i) d += a[i] * b[i];
    return d;
  };
  const std::vector<double>* Q[2] = {&q0, &q1};
  std::vector<double> RQ[2] = {Rmul(q0), Rmul(q1)}, LQ[2] = {Lmul(q0), Lmul(q1)};
  double tr_mr = n, tr_mlmr = (n - 1) * rho;
  for (int a = 0; a < 2; ++a) {
    tr_mr -= dot(*Q[a], RQ[a]);
    tr_mlmr -= 2 * dot(LQ[a], RQ[a]);  // tr(P L R) + tr(L P R)
    for (int b = 0; b < 2; ++b) tr_mlmr += dot(*Q[a], LQ[b]) * dot(*Q[b], RQ[a]);
  }
  return tr_mr > 0 ? tr_mlmr / tr_mr : 0.0;
}

// The AR(1) correlation whose expected lag-one estimate (line removed, N samples) is r.
double unbiased_lag1(double r, std::size_t N, double max_rho) {
  if (N < 4 || !(r > expected_lag1(0.0, N))) return 0.0;
  if (r >= expected_lag1(max_rho, N)) return max_rho;
  double lo = 0.0, hi = max_rho;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    (expected_lag1(mid, N) < r ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Gls fit_gls(const GlsInput& in,
            double max_rho,
            std::optional<double> fixed_rho = std::nullopt,
            std::optional<std::pair<double, double>> start = std::nullopt,
            double min_rho = 0.0) {
  Gls g;
  const std::size_t N = in.t.size();
  if (N < 3) return g;
  double c = 0, n = 0;
  if (start) {
    c = start->first;
    n = start->second;
  } else {
    // Log-linear start on the points with Y > 0.
    std::vector<double> tt, ly;
    for (std::size_t i = 0; i < N; ++i) {
      const double y = in.a[i] * in.a[i] - in.p2_sub;
      if (y > 0) {
        tt.push_back(in.t[i]);
        ly.push_back(0.5 * std::log(y));
      }
    }
    if (tt.size() < 3) return g;
    const Line l = fit_line(tt, ly);
    c = l.intercept;
    n = l.slope;
  }
  double s2 = 0, cov[3] = {0, 0, 0};
  std::vector<double> resid;
  double rho = 0.0;
  if (!gls_at(in, rho, c, n, s2, cov, &resid)) return g;
  // White-noise errors (rho = 0), reported beside the calibrated ones.
  g.n_err_white = std::sqrt(std::max(0.0, cov[2]));
  if (fixed_rho) {
    rho = *fixed_rho;
    if (rho > 0 && !gls_at(in, rho, c, n, s2, cov, &resid)) return g;
  } else {
    // Iterate rho with the fit. The lag-one autocorrelation of regression residuals is biased
    // low by about (1 + 4 rho) / N for a short series (trend and level are fitted); corrected
    // here and kept in [min_rho, max_rho]: a negative estimate is noise, not anti-correlation,
    // and min_rho is the estimate from the noise-only samples.
    rho = std::min(min_rho, max_rho);
    if (rho > 0 && !gls_at(in, rho, c, n, s2, cov, &resid)) return g;
    for (int it = 0; it < 6; ++it) {
      const double r = lag1(resid);
      const double next = std::clamp(std::max(unbiased_lag1(r, N, max_rho), min_rho), 0.0, max_rho);
      if (std::abs(next - rho) < 1e-3) break;
      rho = next;
      if (!gls_at(in, rho, c, n, s2, cov, &resid)) return g;
    }
  }
  g.ok = true;
  g.c = c;
  g.n = n;
  g.var_c = std::max(0.0, cov[0]);
  g.cov_cn = cov[1];
  g.var_n = std::max(0.0, cov[2]);
  g.rho = rho;
  return g;
}

double median_step(std::span<const double> t) {
  std::vector<double> d;
  for (std::size_t i = 1; i < t.size(); ++i) d.push_back(t[i] - t[i - 1]);
  if (d.empty()) return 1.0;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

}  // namespace

double pooled_noise_correlation(std::span<const double> t,
                                const std::vector<std::span<const double>>& series,
                                const std::vector<std::size_t>& ends,
                                double max_correlation) {
  double num = 0, den = 0, segments = 0, samples = 0;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const std::size_t b = std::min(ends[k], series[k].size());
    if (b < 8) continue;
    std::vector<double> sq(b);
    for (std::size_t i = 0; i < b; ++i) sq[i] = series[k][i] * series[k][i];
    const Line trend = fit_line(t.subspan(0, b), sq);
    std::vector<double> d(b);
    for (std::size_t i = 0; i < b; ++i) d[i] = sq[i] - (trend.intercept + trend.slope * t[i]);
    double var = 0;
    for (double v : d) var += v * v;
    if (!(var > 0)) continue;
    // Weighted by each segment's noise power: the loud modes are those whose noise matters for a
    // growing mode's fit (a mode with only the white pixel-level noise says little about it).
    for (std::size_t i = 1; i < b; ++i) num += d[i] * d[i - 1];
    den += var;
    segments += 1;
    samples += static_cast<double>(b);
  }
  if (segments == 0) return 0.0;
  const double r2 = num / den;
  const auto mean_len = static_cast<std::size_t>(std::lround(samples / segments));
  // The bias of a lag-one estimate after removing a line, inverted exactly for the mean
  // segment length (A^2 has correlation rho^2 per step).
  const double cap2 = max_correlation * max_correlation;
  return std::min(std::sqrt(unbiased_lag1(r2, mean_len, cap2)), max_correlation);
}

const char* fit_method_description() {
  return "GLS fit of A^2 - P2 = A0^2 exp(2 n t) with var proportional to A0^2 exp(2 n t) + P2/2 "
         "and AR(1) noise in time (lag-one correlation estimated from the residuals); s.e. from "
         "the GLS covariance plus the propagated plateau error (docs/theory.md)";
}

ModeFit fit_mode(std::span<const double> t,
                 std::span<const double> a,
                 double k_per_m,
                 const FitOptions& o,
                 std::optional<double> linear_end_s,
                 std::optional<double> noise_correlation) {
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

  // 1. Cut at the first sample with A >= 0.4 lambda, or at the end of the linear regime.
  const double limit = o.max_amplitude_per_wavelength / k_per_m;
  std::size_t end = N;
  for (std::size_t i = 0; i < N; ++i) {
    if (a[i] >= limit) {
      end = i;
      fit.reached_nonlinear = true;
      break;
    }
    if (linear_end_s && t[i] >= *linear_end_s) {
      end = i;
      break;
    }
  }

  // 2. Hinge fit on ln A over [0, end).
  const double floor_a = std::numeric_limits<double>::min();
  std::vector<double> loga(end);
  for (std::size_t i = 0; i < end; ++i) loga[i] = std::log(std::max(a[i], floor_a));
  std::size_t best_b = 0;
  double best_sse = std::numeric_limits<double>::infinity();
  if (end >= min_plateau + min_pts) {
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
  }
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
    const Line trend = fit_line(t.subspan(0, best_b), sq);
    std::vector<double> d(best_b);
    for (std::size_t i = 0; i < best_b; ++i) d[i] = sq[i] - (trend.intercept + trend.slope * t[i]);
    const double r2 = lag1(d);
    // A^2 has correlation rho^2 per step: invert for rho^2, then take the root.
    const double cap2 = o.max_correlation * o.max_correlation;
    rho_plateau = std::min(std::sqrt(unbiased_lag1(r2, best_b, cap2)), o.max_correlation);
  }
  if (noise_correlation)
    rho_plateau = std::max(rho_plateau, std::min(*noise_correlation, o.max_correlation));
  const double b_eff = std::max(1.0, bd * (1 - r_plateau) / (1 + r_plateau));
  const double p2_err = std::sqrt(var_sq / b_eff);
  fit.plateau_m = plateau;
  fit.plateau_stderr_m = std::sqrt(var_a / b_eff);
  fit.plateau_end_s = t[std::min(best_b, N - 1)];

  double max_a = 0;
  for (std::size_t i = 0; i < N; ++i) max_a = std::max(max_a, a[i]);
  if (!(plateau > 0) || max_a < o.min_growth_factor * plateau) {
    fit.status = ModeStatus::kNoGrowth;
    fit.note = "amplitude stays within " + std::to_string(o.min_growth_factor) + " x its plateau";
    return fit;
  }

  // 3. Fit window [w0, w1).
  auto window_from = [&](double factor, std::size_t last) {
    std::size_t i = last;
    while (i > best_b && a[i - 1] > factor * plateau) --i;
    return i;
  };
  std::size_t w0 = end, w1 = end;
  const bool user_window = o.window_start_s || o.window_end_s;
  if (user_window) {
    const double ts = o.window_start_s.value_or(t.front());
    const double te = o.window_end_s.value_or(t.back());
    w0 = N;
    w1 = 0;
    for (std::size_t i = 0; i < N; ++i) {
      if (t[i] >= ts && t[i] <= te) {
        w0 = std::min(w0, i);
        w1 = std::max(w1, i + 1);
      }
    }
    if (w0 >= w1) w0 = w1 = 0;
  } else {
    w0 = window_from(o.onset_factor, end);
    w1 = end;
  }
  const std::size_t count = w1 > w0 ? w1 - w0 : 0;
  if (count < min_pts) {
    fit.status = ModeStatus::kTooFewPoints;
    fit.note = "fit window has " + std::to_string(count) + " samples below 0.4 lambda; need " +
               std::to_string(min_pts) + " (record faster, or start earlier)";
    if (count > 0) {
      fit.window_start_s = t[w0];
      fit.window_end_s = t[w1 - 1];
    }
    return fit;
  }

  // 4. GLS fit with AR(1) noise.
  auto input = [&](std::size_t lo, std::size_t hi, double p2_sub) {
    GlsInput in;
    in.t = t.subspan(lo, hi - lo);
    in.a = a.subspan(lo, hi - lo);
    in.p2_sub = o.subtract_plateau ? p2_sub : 0.0;
    in.q = 0.5 * p2;
    in.dt = median_step(t.subspan(lo, hi - lo));
    return in;
  };
  const Gls e =
      fit_gls(input(w0, w1, p2), o.max_correlation, std::nullopt, std::nullopt, rho_plateau);
  if (!e.ok || !(e.n > 0)) {
    fit.status = ModeStatus::kNoGrowth;
    fit.note = e.ok ? "fitted rate is not positive" : "exponential fit did not converge";
    return fit;
  }
  // The plateau's noise power is itself an estimate: refit with P2 +- its standard error (at
  // the same rho) and propagate the change.
  double n_plateau_err = 0;
  if (o.subtract_plateau && p2_err > 0) {
    const auto from = std::make_pair(e.c, e.n);
    const Gls hi = fit_gls(input(w0, w1, p2 + p2_err), o.max_correlation, e.rho, from);
    const Gls lo =
        fit_gls(input(w0, w1, std::max(0.0, p2 - p2_err)), o.max_correlation, e.rho, from);
    if (hi.ok && lo.ok) n_plateau_err = 0.5 * std::abs(hi.n - lo.n);
  }
  // Alternative admissible windows, reported as a diagnostic of the window choice.
  double spread = 0;
  if (!user_window) {
    const std::size_t alt[3][2] = {{window_from(o.onset_factor * 1.5, end), end},
                                   {window_from(o.onset_factor / 1.5, end), end},
                                   {w0, end - 1}};
    for (const auto& w : alt) {
      if (w[1] <= w[0] || w[1] - w[0] < min_pts) continue;
      const Gls g =
          fit_gls(input(w[0], w[1], p2), o.max_correlation, e.rho, std::make_pair(e.c, e.n));
      if (g.ok) spread = std::max(spread, std::abs(g.n - e.n));
    }
  }
  const auto tw = t.subspan(w0, count);
  fit.status = ModeStatus::kGrew;
  fit.n_per_s = e.n;
  fit.n_stderr_plateau_per_s = n_plateau_err;
  // The window choice: the spread over the alternative admissible windows, added in
  // quadrature (docs/theory.md: with time-correlated noise the fit on one window understates
  // how much the rate moves with the window, and the correlation estimate is biased low).
  fit.n_stderr_per_s = std::sqrt(e.var_n + n_plateau_err * n_plateau_err + spread * spread);
  fit.n_stderr_white_per_s = e.n_err_white;
  fit.noise_correlation = e.rho;
  fit.window_spread_per_s = spread;
  fit.a0_m = std::exp(e.c);
  fit.a0_stderr_m = fit.a0_m * std::sqrt(e.var_c);
  fit.window_start_s = tw.front();
  fit.window_end_s = tw.back();
  fit.window_points = count;
  fit.efolds = e.n * (tw.back() - tw.front());
  // 5. Onset: the plateau line meets the exponential; delta-method error from (c, n) and ln P.
  fit.onset_s = (std::log(plateau) - e.c) / e.n;
  {
    const double ton = fit.onset_s;
    const double var_lnp = std::pow(fit.plateau_stderr_m / plateau, 2);
    const double var_n = fit.n_stderr_per_s * fit.n_stderr_per_s;
    const double v = (e.var_c + ton * ton * var_n + 2 * ton * e.cov_cn + var_lnp) / (e.n * e.n);
    fit.onset_stderr_s = std::sqrt(std::max(0.0, v));
  }
  double rms = 0;
  std::size_t used = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double y = tw.size() ? a[w0 + i] * a[w0 + i] - (o.subtract_plateau ? p2 : 0.0) : 0.0;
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
