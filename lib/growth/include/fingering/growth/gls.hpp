#pragma once
// The statistics under the mode fit (exponential_fit.hpp, docs/theory.md "Growth rates and their
// errors"): straight lines, the time correlation of the noise (an AR(1) process plus white noise,
// Eq. G3), the short-series bias of lag-k autocorrelations (G3a) and its inverse, and the
// generalised least squares of A^2 - P2 = A0^2 exp(2 n t) with its second-order bias (G6). The
// `detail` names are the mode fit's building blocks, public so they can be unit-tested.
#include <cstddef>
#include <optional>
#include <span>
#include <utility>
#include <vector>

namespace fingering::growth {

/// Time correlation of a mode's noise (Eq. G3): an AR(1) process plus white noise,
/// corr(e_i, e_j) = correlated_fraction * rho^{|t_i - t_j| / dt} for i != j.
struct NoiseCorrelation {
  double rho = 0;                  ///< AR(1) correlation per median frame step
  double correlated_fraction = 1;  ///< w: the AR(1) part's share of the variance
};

/// Time correlation of the noise per median frame step, pooled over noise-only segments
/// (power[i] over [0, ends[i]), power = A^2 less any fitted signal power): detrended by a line
/// per segment; for Gaussian noise with
/// corr(lag k) = w rho^k its lag-k correlation is w^2 rho^2k (Eq. G3b), fitted over lags 1-6
/// with the short-series bias inverted (G3a). Returns rho = 0 when the segments are too short.
NoiseCorrelation pooled_noise_correlation(std::span<const double> time_s,
                                          const std::vector<std::span<const double>>& power,
                                          const std::vector<std::size_t>& ends,
                                          double max_correlation);

namespace detail {

/// Least-squares line y = intercept + slope x and its residual sum of squares.
struct Line {
  double intercept = 0, slope = 0, sse = 0;
};

Line fit_line(std::span<const double> x, std::span<const double> y);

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
inline double long_run_factor(const Corr& c) { return 1.0 + 2.0 * c.w * c.rho / (1.0 - c.rho); }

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

/// Lag-one autocorrelation by index (the frames are near-evenly spaced; dt is their median step).
double lag1(const std::vector<double>& e);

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

LagTraces lag_traces(double rho, std::size_t N, std::size_t K);

/// E[lag-one estimate] of an AR(1) series with correlation rho, N samples, a line removed (G3a).
double expected_lag1(double rho, std::size_t N);

/// The AR(1) correlation whose expected lag-one estimate (line removed, N samples) is r.
double unbiased_lag1(double r, std::size_t N, double max_rho);

/// The GLS fit of one window (parameters (ln A0, n)): at the `fixed` correlation model, or with
/// an AR(1) rho iterated with the fit and never below `floor`'s long-run variance; from `start`
/// or from a log-linear fit. ok = false when it cannot proceed.
Gls fit_gls(const GlsInput& in,
            double max_rho,
            std::optional<Corr> fixed = std::nullopt,
            std::optional<std::pair<double, double>> start = std::nullopt,
            Corr floor = {0.0, 1.0});

/// Median of the steps between successive times (1 when there is none).
double median_step(std::span<const double> t);

}  // namespace detail
}  // namespace fingering::growth
