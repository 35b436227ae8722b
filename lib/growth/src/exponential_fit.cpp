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
// residuals correlated in time as an AR(1) process plus white noise (Eq. G3):
// corr(e_i, e_j) = w rho^{|t_i - t_j| / dt} for i != j, w the correlated fraction of the
// variance (w = 1: pure AR(1)). Whitened exactly by the Kalman filter of that state-space model
// (the innovations divided by their standard deviations; Prais-Winsten when w = 1, uneven
// spacing allowed), solved by Gauss-Newton with the variance weights refreshed each step (IRLS).
struct Corr {
  double rho = 0;  // AR(1) correlation per reference step dt
  double w = 1;    // correlated fraction of the variance
};

// Long-run variance of a unit-variance stationary series per sample, 1 + 2 sum_k corr(lag k):
// what the error of a slope or a mean scales with. Used to pick the more conservative of two
// noise models.
double long_run_factor(const Corr& c) { return 1.0 + 2.0 * c.w * c.rho / (1.0 - c.rho); }

struct Gls {
  bool ok = false;
  double c = 0, n = 0;
  double var_c = 0, var_n = 0, cov_cn = 0;
  Corr corr;
  double n_err_white = 0;
  double bias_n = 0;  // the second-order bias taken off n (Eq. G6)
};

struct GlsInput {
  std::span<const double> t;
  std::span<const double> a;
  double p2_sub = 0;  // subtracted noise power (0: plain fit)
  double q = 0;       // variance floor P2 / 2
  double dt = 1;      // reference step for rho
  // (ln A0, n) the variance weights are computed from; none: the current iterate (IRLS).
  std::optional<std::pair<double, double>> weights_from;
};

// One GLS fit at a fixed correlation model, starting from (c, n). Returns false when it cannot
// proceed.
bool gls_at(const GlsInput& in,
            const Corr& corr,
            double& c,
            double& n,
            double& s2,
            double cov[3],
            std::vector<double>* std_resid,
            double bias[2]) {
  const std::size_t N = in.t.size();
  std::vector<double> e(N), j0(N), j1(N);
  // Kalman filter gains of x_i = phi_i x_{i-1} + eta_i (var x = w), e_i = x_i + white (var
  // 1 - w); they do not depend on the data, so they are computed once per model.
  std::vector<double> phi(N, 0.0), gain(N), sd(N);
  {
    const double w = std::clamp(corr.w, 0.0, 1.0), white = 1.0 - w;
    double p = 0;
    for (std::size_t i = 0; i < N; ++i) {
      double pp = w;
      if (i > 0) {
        phi[i] = corr.rho > 0 ? std::pow(corr.rho, (in.t[i] - in.t[i - 1]) / in.dt) : 0.0;
        pp = phi[i] * phi[i] * p + w * (1.0 - phi[i] * phi[i]);
      }
      const double f = std::max(pp + white, 1e-300);
      gain[i] = pp / f;
      sd[i] = std::sqrt(f);
      p = pp * (1.0 - gain[i]);
    }
  }
  auto whiten = [&](std::vector<double>& v) {
    double m = 0;
    for (std::size_t i = 0; i < N; ++i) {
      const double pred = i > 0 ? phi[i] * m : 0.0;
      const double innov = v[i] - pred;
      m = pred + gain[i] * innov;
      v[i] = innov / sd[i];
    }
  };
  auto evaluate = [&](double cc, double nn) {
    double sse = 0;
    for (std::size_t i = 0; i < N; ++i) {
      const double f = std::exp(2 * cc + 2 * nn * in.t[i]);
      const double fw =
          in.weights_from
              ? std::exp(2 * in.weights_from->first + 2 * in.weights_from->second * in.t[i])
              : f;
      const double d = std::sqrt(fw + in.q);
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
  cov[0] = s2 * a11 / det;   // var c
  cov[1] = -s2 * a01 / det;  // cov c n
  cov[2] = s2 * a00 / det;   // var n
  // Second-order bias of the estimate (Eq. G6): the model is curved in (c, n), so a symmetric
  // error of (c, n) raises the fitted curve, E[f(c^, n^)] - f ~ 1/2 tr(H_i Cov), and the fit
  // pays for it with a biased slope, b = -1/2 (J'J)^-1 J' W q, q_i = tr(H_i Cov) standardised
  // and whitened like the residuals (Box 1971, for a fixed covariance model). H_i of
  // exp(2c + 2nt) is 4 f [[1, t], [t, t^2]]. The weights make late samples count most, so the
  // design is skewed to early times and the bias in n is positive, of the order var(n) / n.
  std::vector<double> qv(N);
  for (std::size_t i = 0; i < N; ++i) {
    const double f = std::exp(2 * c + 2 * n * in.t[i]);
    const double fw =
        in.weights_from
            ? std::exp(2 * in.weights_from->first + 2 * in.weights_from->second * in.t[i])
            : f;
    const double ti = in.t[i];
    qv[i] = 4 * f / std::sqrt(fw + in.q) * (cov[0] + 2 * ti * cov[1] + ti * ti * cov[2]);
  }
  whiten(qv);
  double q0 = 0, q1 = 0;
  for (std::size_t i = 0; i < N; ++i) {
    q0 += j0[i] * qv[i];
    q1 += j1[i] * qv[i];
  }
  bias[0] = -0.5 * (a11 * q0 - a01 * q1) / det;
  bias[1] = -0.5 * (a00 * q1 - a01 * q0) / det;
  return std::isfinite(c) && std::isfinite(n) && std::isfinite(bias[0]) && std::isfinite(bias[1]);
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

// Expected lag-k autocorrelations (ratio of expectations) of an AR(1) series with correlation
// `rho` and N samples after a straight line is removed by least squares:
//   E[r_k] ~ tr(M L_k M R) / tr(M R),                                           (Eq. G3a)
// M = I - Q Q^T the residual projector (Q orthonormal basis of {1, i}), L_k the symmetric lag-k
// matrix (1/2 on both k-th off-diagonals), R_ij = rho^|i-j| (rho = 0: R = I, white noise). O(N)
// per lag via the AR recursion for R q. For a correlation time comparable to the series this is
// far from the first-order rho - (1 + 3 rho)/N, which is why the estimates below invert it
// exactly instead. Returns the numerators for k = 1..K (num[k - 1]) and the denominator.
struct LagTraces {
  std::vector<double> num;
  double den = 0;
};

LagTraces lag_traces(double rho, std::size_t N, std::size_t K) {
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
  auto Lmul = [&](const std::vector<double>& q, std::size_t k) {
    std::vector<double> out(N, 0.0);
    for (std::size_t i = 0; i < N; ++i) {
      if (i >= k) out[i] += 0.5 * q[i - k];
      if (i + k < N) out[i] += 0.5 * q[i + k];
    }
    return out;
  };
  auto dot = [&](const std::vector<double>& a, const std::vector<double>& b) {
    double d = 0;
    for (std::size_t i = 0; i < N; ++i) d += a[i] * b[i];
    return d;
  };
  const std::vector<double>* Q[2] = {&q0, &q1};
  const std::vector<double> RQ[2] = {Rmul(q0), Rmul(q1)};
  LagTraces out;
  out.den = n;
  for (int a = 0; a < 2; ++a) out.den -= dot(*Q[a], RQ[a]);
  for (std::size_t k = 1; k <= K; ++k) {
    const std::vector<double> LQ[2] = {Lmul(q0, k), Lmul(q1, k)};
    double tr = k < N ? (n - static_cast<double>(k)) * std::pow(rho, static_cast<double>(k)) : 0.0;
    for (int a = 0; a < 2; ++a) {
      tr -= 2 * dot(LQ[a], RQ[a]);  // tr(P L R) + tr(L P R)
      for (int b = 0; b < 2; ++b) tr += dot(*Q[a], LQ[b]) * dot(*Q[b], RQ[a]);
    }
    out.num.push_back(tr);
  }
  return out;
}

double expected_lag1(double rho, std::size_t N) {
  const LagTraces tr = lag_traces(rho, N, 1);
  return tr.den > 0 ? tr.num[0] / tr.den : 0.0;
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
            std::optional<Corr> fixed = std::nullopt,
            std::optional<std::pair<double, double>> start = std::nullopt,
            Corr floor = {0.0, 1.0}) {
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
  double s2 = 0, cov[3] = {0, 0, 0}, bias[2] = {0, 0};
  std::vector<double> resid;
  Corr corr{0.0, 1.0};
  if (!gls_at(in, corr, c, n, s2, cov, &resid, bias)) return g;
  // White-noise errors (rho = 0), reported beside the calibrated ones.
  g.n_err_white = std::sqrt(std::max(0.0, cov[2]));
  // Under correlated noise the variance weights stay those of this white-noise fit (Eq. G2a).
  // Refreshed with the correlated fit's own iterate, the weights follow that fit's error and
  // the fit feeds back on itself: measured, rates biased low by 0.6-0.8 % at tau = 0.4-1 s
  // (docs/calibration.md). The white-noise fit's rate is unbiased there (only its errors are
  // wrong), so weights taken from it are not tied to the correlated fit's error.
  GlsInput in_fixed = in;
  in_fixed.weights_from = std::make_pair(c, n);
  auto positive = [](const Corr& x) { return x.rho > 0 && x.w > 0; };
  if (fixed) {
    corr = *fixed;
    if (positive(corr) && !gls_at(in_fixed, corr, c, n, s2, cov, &resid, bias)) return g;
  } else {
    // Iterate an AR(1) rho with the fit. The lag-one autocorrelation of regression residuals is
    // biased low for a short series (trend and level are fitted); inverted exactly (G3a) and
    // kept in [0, max_rho]: a negative estimate is noise, not anti-correlation. `floor` is the
    // model from the noise-only samples; the one with the larger long-run variance is used.
    floor.rho = std::min(floor.rho, max_rho);
    corr = floor;
    if (positive(corr) && !gls_at(in_fixed, corr, c, n, s2, cov, &resid, bias)) return g;
    for (int it = 0; it < 6; ++it) {
      const double r = lag1(resid);
      Corr next{std::clamp(unbiased_lag1(r, N, max_rho), 0.0, max_rho), 1.0};
      if (long_run_factor(next) <= long_run_factor(floor)) next = floor;
      if (std::abs(next.rho - corr.rho) < 1e-3 && std::abs(next.w - corr.w) < 1e-3) break;
      corr = next;
      if (!gls_at(in_fixed, corr, c, n, s2, cov, &resid, bias)) return g;
    }
  }
  g.ok = true;
  // The second-order (curvature) bias of the last fit removed (Eq. G6). Measured on the
  // calibration set it was +0.1 to +0.3 % under AR(1) noise (larger where the window ends at a
  // low signal-to-noise ratio, the rate's error being larger there) and the correction takes
  // 0.1-0.25 % off (docs/calibration.md).
  g.c = c - bias[0];
  g.n = n - bias[1];
  g.bias_n = bias[1];
  g.var_c = std::max(0.0, cov[0]);
  g.cov_cn = cov[1];
  g.var_n = std::max(0.0, cov[2]);
  g.corr = corr;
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

NoiseCorrelation pooled_noise_correlation(std::span<const double> t,
                                          const std::vector<std::span<const double>>& power,
                                          const std::vector<std::size_t>& ends,
                                          double max_correlation) {
  // Lags 1..kLags of the detrended A^2: lag one alone cannot tell an AR(1) process from an
  // AR(1) process plus white noise (pixel-level noise on the interface), and the white part
  // hides most of the long-run correlation that the rate's error depends on.
  constexpr std::size_t kLags = 6;
  std::vector<double> num(kLags, 0.0);
  double den = 0, segments = 0, samples = 0;
  for (std::size_t k = 0; k < power.size(); ++k) {
    const std::size_t b = std::min(ends[k], power[k].size());
    if (b < 8) continue;
    const std::span<const double> sq = power[k].subspan(0, b);
    const Line trend = fit_line(t.subspan(0, b), sq);
    std::vector<double> d(b);
    for (std::size_t i = 0; i < b; ++i) d[i] = sq[i] - (trend.intercept + trend.slope * t[i]);
    double var = 0;
    for (double v : d) var += v * v;
    if (!(var > 0)) continue;
    // Weighted by each segment's noise power: the loud modes are those whose noise matters for a
    // growing mode's fit (a mode with only the white pixel-level noise says little about it).
    for (std::size_t lag = 1; lag <= kLags; ++lag) {
      for (std::size_t i = lag; i < b; ++i) num[lag - 1] += d[i] * d[i - lag];
    }
    den += var;
    segments += 1;
    samples += static_cast<double>(b);
  }
  NoiseCorrelation out;
  if (segments == 0) return out;
  std::vector<double> r(kLags);
  for (std::size_t lag = 0; lag < kLags; ++lag) r[lag] = num[lag] / den;
  const auto mean_len = static_cast<std::size_t>(std::lround(samples / segments));
  // For Gaussian noise with corr(eps_i, eps_j) = w rho^|i-j| (i != j), A^2 has the correlation
  // matrix (1 - W) I + W R(phi), W = w^2, phi = rho^2 (Eq. G3b). Its expected lag-k estimates
  // after a line is removed (G3a, for the mean segment length) are linear-fractional in W; (W, phi)
  // are fitted to the observed r_1..r_6 by least squares on a grid (rho in steps of 0.002).
  const LagTraces white = lag_traces(0.0, mean_len, kLags);
  double best = std::numeric_limits<double>::infinity();
  for (int step = 1;; ++step) {
    const double rho = 0.002 * step;
    if (rho > max_correlation + 1e-12) break;
    const LagTraces ar = lag_traces(rho * rho, mean_len, kLags);
    for (int wi = 1; wi <= 100; ++wi) {
      const double W = 0.01 * wi;
      const double d = (1 - W) * white.den + W * ar.den;
      if (!(d > 0)) continue;
      double sse = 0;
      for (std::size_t lag = 0; lag < kLags; ++lag) {
        const double e = ((1 - W) * white.num[lag] + W * ar.num[lag]) / d - r[lag];
        sse += e * e;
      }
      if (sse < best) {
        best = sse;
        out.rho = rho;
        out.correlated_fraction = std::sqrt(W);
      }
    }
  }
  // White noise (W = 0) unless the correlated model fits significantly better: with W near 0,
  // rho is not identified, and a small W at a rho near the cap would still inflate the errors
  // (long-run factor 1 + 2 w rho / (1 - rho)). Each r_k of white noise has a variance of about
  // 1 / (pooled samples); two fitted parameters: chi^2_2 at 99 % is 9.21.
  double sse0 = 0;
  for (std::size_t lag = 0; lag < kLags; ++lag)
    sse0 += std::pow(white.num[lag] / white.den - r[lag], 2);
  if ((sse0 - best) * samples < 9.21) out = NoiseCorrelation{};
  return out;
}

const char* fit_method_description() {
  return "GLS fit of A^2 - P2 = A0^2 exp(2 n t) with var proportional to A0^2 exp(2 n t) + P2/2 "
         "and AR(1) plus white noise in time (correlation w rho^k, fitted to the lags 1-6 of the "
         "noise pooled over all modes, or the mode's own AR(1) estimate if larger), less its "
         "second-order bias; s.e. from the GLS covariance plus the propagated plateau and window "
         "errors (docs/theory.md)";
}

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
  const Gls e = fit_gls(input(w0, w1, p2), o.max_correlation, std::nullopt, std::nullopt, floor);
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
    const Gls hi = fit_gls(input(w0, w1, p2 + p2_err), o.max_correlation, e.corr, from);
    const Gls lo =
        fit_gls(input(w0, w1, std::max(0.0, p2 - p2_err)), o.max_correlation, e.corr, from);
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
          fit_gls(input(w[0], w[1], p2), o.max_correlation, e.corr, std::make_pair(e.c, e.n));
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
  fit.n_bias_correction_per_s = e.bias_n;
  fit.noise_correlation = e.corr.rho;
  fit.noise_correlated_fraction = e.corr.w;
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
