#include "fingering/growth/gls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "noise_lags.hpp"

namespace fingering::growth {
namespace detail {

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

namespace {

// The Kalman filter of the AR(1)-plus-white noise model, x_i = phi_i x_{i-1} + eta_i (var x =
// w), e_i = x_i + white (var 1 - w): its gains do not depend on the data, so they are computed
// once per model and then whiten the residuals, the Jacobian's columns and the bias term alike.
class Whitener {
 public:
  Whitener(const GlsInput& in, const Corr& corr)
      : phi_(in.t.size(), 0.0), gain_(in.t.size()), sd_(in.t.size()) {
    const std::size_t N = in.t.size();
    const double w = std::clamp(corr.w, 0.0, 1.0), white = 1.0 - w;
    double p = 0;
    for (std::size_t i = 0; i < N; ++i) {
      double pp = w;
      if (i > 0) {
        phi_[i] = corr.rho > 0 ? std::pow(corr.rho, (in.t[i] - in.t[i - 1]) / in.dt) : 0.0;
        pp = phi_[i] * phi_[i] * p + w * (1.0 - phi_[i] * phi_[i]);
      }
      const double f = std::max(pp + white, 1e-300);
      gain_[i] = pp / f;
      sd_[i] = std::sqrt(f);
      p = pp * (1.0 - gain_[i]);
    }
  }

  /// v's innovations, each divided by its standard deviation: white, unit-variance under the
  /// model.
  void operator()(std::vector<double>& v) const {
    double m = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const double pred = i > 0 ? phi_[i] * m : 0.0;
      const double innov = v[i] - pred;
      m = pred + gain_[i] * innov;
      v[i] = innov / sd_[i];
    }
  }

 private:
  std::vector<double> phi_, gain_, sd_;
};

// The model power f_i = exp(2c + 2n t_i) and the standard deviation d_i = sqrt(fw_i + q) that
// standardises sample i (fw from the white fit's (c, n) where the weights are fixed, Eq. G2a).
struct ModelPoint {
  double f = 0;
  double d = 0;
};
ModelPoint model_point(const GlsInput& in, double c, double n, std::size_t i) {
  ModelPoint p;
  p.f = std::exp(2 * c + 2 * n * in.t[i]);
  const double fw =
      in.weights_from ? std::exp(2 * in.weights_from->first + 2 * in.weights_from->second * in.t[i])
                      : p.f;
  p.d = std::sqrt(fw + in.q);
  return p;
}

// The whitened, standardised residuals e and Jacobian columns (j0 = de/dc, j1 = de/dn, up to
// sign) of the model Y_i = A_i^2 - P2 = f_i, refreshed by evaluate(c, n).
struct Residuals {
  std::vector<double> e, j0, j1;

  explicit Residuals(std::size_t N) : e(N), j0(N), j1(N) {}

  /// The whitened sum of squares at (c, n); `std_resid`, if given, gets the standardised
  /// residuals before whitening (what the AR(1) iteration estimates rho from).
  double evaluate(const GlsInput& in,
                  const Whitener& whiten,
                  double c,
                  double n,
                  std::vector<double>* std_resid) {
    double sse = 0;
    for (std::size_t i = 0; i < e.size(); ++i) {
      const ModelPoint p = model_point(in, c, n, i);
      const double y = in.a[i] * in.a[i] - in.p2_sub;
      e[i] = (y - p.f) / p.d;
      j0[i] = 2 * p.f / p.d;
      j1[i] = 2 * in.t[i] * p.f / p.d;
    }
    if (std_resid) *std_resid = e;
    whiten(e);
    whiten(j0);
    whiten(j1);
    for (double v : e) sse += v * v;
    return sse;
  }
};

// J'J of the whitened Jacobian.
struct Normal {
  double a00 = 0, a01 = 0, a11 = 0;
  double det() const { return a00 * a11 - a01 * a01; }
};
Normal normal_matrix(const Residuals& r) {
  Normal m;
  for (std::size_t i = 0; i < r.j0.size(); ++i) {
    m.a00 += r.j0[i] * r.j0[i];
    m.a01 += r.j0[i] * r.j1[i];
    m.a11 += r.j1[i] * r.j1[i];
  }
  return m;
}

// Gauss-Newton with step halving from (c, n) until the step is below 1e-11 relative (at most
// 100 iterations). Returns false when the normal matrix is singular or the model overflows.
bool gauss_newton(const GlsInput& in,
                  const Whitener& whiten,
                  Residuals& r,
                  double& c,
                  double& n,
                  std::vector<double>* std_resid) {
  double sse = r.evaluate(in, whiten, c, n, std_resid);
  for (int iter = 0; iter < 100; ++iter) {
    Normal m;
    double b0 = 0, b1 = 0;
    for (std::size_t i = 0; i < r.e.size(); ++i) {
      m.a00 += r.j0[i] * r.j0[i];
      m.a01 += r.j0[i] * r.j1[i];
      m.a11 += r.j1[i] * r.j1[i];
      b0 += r.j0[i] * r.e[i];
      b1 += r.j1[i] * r.e[i];
    }
    const double det = m.det();
    if (!(det > 0) || !std::isfinite(det)) return false;
    const double dc = (m.a11 * b0 - m.a01 * b1) / det, dn = (m.a00 * b1 - m.a01 * b0) / det;
    double step = 1.0, trial = 0;
    for (int h = 0; h < 30; ++h, step *= 0.5) {
      trial = r.evaluate(in, whiten, c + step * dc, n + step * dn, std_resid);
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
  return true;
}

// Second-order bias of the estimate (Eq. G6): the model is curved in (c, n), so a symmetric
// error of (c, n) raises the fitted curve, E[f(c^, n^)] - f ~ 1/2 tr(H_i Cov), and the fit
// pays for it with a biased slope, b = -1/2 (J'J)^-1 J' W q, q_i = tr(H_i Cov) standardised
// and whitened like the residuals (Box 1971, for a fixed covariance model). H_i of
// exp(2c + 2nt) is 4 f [[1, t], [t, t^2]]. The weights make late samples count most, so the
// design is skewed to early times and the bias in n is positive, of the order var(n) / n.
void second_order_bias(const GlsInput& in,
                       const Whitener& whiten,
                       const Residuals& r,
                       const Normal& m,
                       double c,
                       double n,
                       const double cov[3],
                       double bias[2]) {
  const std::size_t N = in.t.size();
  std::vector<double> qv(N);
  for (std::size_t i = 0; i < N; ++i) {
    const ModelPoint p = model_point(in, c, n, i);
    const double ti = in.t[i];
    qv[i] = 4 * p.f / p.d * (cov[0] + 2 * ti * cov[1] + ti * ti * cov[2]);
  }
  whiten(qv);
  double q0 = 0, q1 = 0;
  for (std::size_t i = 0; i < N; ++i) {
    q0 += r.j0[i] * qv[i];
    q1 += r.j1[i] * qv[i];
  }
  const double det = m.det();
  bias[0] = -0.5 * (m.a11 * q0 - m.a01 * q1) / det;
  bias[1] = -0.5 * (m.a00 * q1 - m.a01 * q0) / det;
}

// One GLS fit at a fixed correlation model, starting from (c, n): the fit, its covariance
// s^2 (J'J)^-1 and its second-order bias. Returns false when it cannot proceed.
bool gls_at(const GlsInput& in,
            const Corr& corr,
            double& c,
            double& n,
            double& s2,
            double cov[3],
            std::vector<double>* std_resid,
            double bias[2]) {
  const std::size_t N = in.t.size();
  const Whitener whiten(in, corr);
  Residuals r(N);
  if (!gauss_newton(in, whiten, r, c, n, std_resid)) return false;
  const double sse = r.evaluate(in, whiten, c, n, std_resid);
  const Normal m = normal_matrix(r);
  const double det = m.det();
  if (!(det > 0)) return false;
  s2 = sse / static_cast<double>(N - 2);
  cov[0] = s2 * m.a11 / det;   // var c
  cov[1] = -s2 * m.a01 / det;  // cov c n
  cov[2] = s2 * m.a00 / det;   // var n
  second_order_bias(in, whiten, r, m, c, n, cov, bias);
  return std::isfinite(c) && std::isfinite(n) && std::isfinite(bias[0]) && std::isfinite(bias[1]);
}

}  // namespace

double lag1(const std::vector<double>& e) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    den += e[i] * e[i];
    if (i > 0) num += e[i] * e[i - 1];
  }
  return den > 0 ? num / den : 0.0;
}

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
            std::optional<Corr> fixed,
            std::optional<std::pair<double, double>> start,
            Corr floor) {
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

}  // namespace detail

using detail::fit_line;
using detail::lag_traces;
using detail::LagTraces;
using detail::Line;

namespace detail {

PooledLags pooled_lags(std::span<const double> t,
                       const std::vector<std::span<const double>>& power,
                       const std::vector<std::size_t>& ends) {
  // Lags 1..kLags of the detrended A^2: lag one alone cannot tell an AR(1) process from an
  // AR(1) process plus white noise (pixel-level noise on the interface), and the white part
  // hides most of the long-run correlation that the rate's error depends on.
  std::vector<double> num(PooledLags::kLags, 0.0);
  double den = 0, segments = 0, samples = 0, den2_per_b = 0;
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
    for (std::size_t lag = 1; lag <= PooledLags::kLags; ++lag) {
      for (std::size_t i = lag; i < b; ++i) num[lag - 1] += d[i] * d[i - lag];
    }
    den += var;
    segments += 1;
    samples += static_cast<double>(b);
    den2_per_b += var * var / static_cast<double>(b);
  }
  PooledLags out;
  if (segments == 0) return out;
  out.r.resize(PooledLags::kLags);
  for (std::size_t lag = 0; lag < PooledLags::kLags; ++lag) out.r[lag] = num[lag] / den;
  out.mean_len = static_cast<std::size_t>(std::lround(samples / segments));
  out.samples = samples;
  out.effective_samples = den * den / den2_per_b;
  return out;
}

double lag1_z(const PooledLags& lags, const NoiseCorrelation& model) {
  if (lags.r.empty() || lags.mean_len < 8 || !(lags.effective_samples > 0)) return 0.0;
  // A^2 of Gaussian noise with corr(lag k) = w rho^k has corr(lag k) = W phi^k, W = w^2,
  // phi = rho^2 (Eq. G3b); its expected lag-one estimate after a line is removed (G3a) ...
  const double W = model.correlated_fraction * model.correlated_fraction;
  const double phi = model.rho * model.rho;
  const LagTraces white = lag_traces(0.0, lags.mean_len, 1);
  const LagTraces ar = lag_traces(phi, lags.mean_len, 1);
  const double d = (1 - W) * white.den + W * ar.den;
  if (!(d > 0)) return 0.0;
  const double expected = ((1 - W) * white.num[0] + W * ar.num[0]) / d;
  // ... and its variance, Bartlett's 1 + 2 sum_j c_j^2 (c_j = W phi^j) per effective sample
  // (the segments' weights, Kish's count).
  const double c2 = phi < 1 ? W * W * phi * phi / (1 - phi * phi) : 1e9;
  const double var = (1 + 2 * c2) / lags.effective_samples;
  return (lags.r[0] - expected) / std::sqrt(var);
}

}  // namespace detail

NoiseCorrelation pooled_noise_correlation(std::span<const double> t,
                                          const std::vector<std::span<const double>>& power,
                                          const std::vector<std::size_t>& ends,
                                          double max_correlation) {
  return detail::noise_correlation_from_lags(detail::pooled_lags(t, power, ends), max_correlation);
}

namespace detail {

NoiseCorrelation noise_correlation_from_lags(const PooledLags& lags, double max_correlation) {
  constexpr std::size_t kLags = PooledLags::kLags;
  const double samples = lags.samples;
  const std::vector<double>& r = lags.r;
  const std::size_t mean_len = lags.mean_len;
  NoiseCorrelation out;
  if (r.empty()) return out;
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

}  // namespace detail
}  // namespace fingering::growth
