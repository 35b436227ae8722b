#pragma once
// Growth of one mode: plateau, exponential fit window, A = A0 exp(n t), onset, and standard errors
// that cover the truth (paper Sec. 3, Fig. 5 and Fig. 12; method and calibration in
// docs/theory.md "Growth rates and their errors" and docs/calibration.md).
//
// The method, for the amplitude series A(t) of one wavenumber k:
//  1. Exponential growth is only expected while A < 0.4 lambda = 0.4 / k (Taylor's criterion as
//     used by the paper) and before the interface as a whole leaves the linear regime (the
//     `linear_end_s` argument, from analyse_growth); the series is cut at the first such time.
//  2. The noise plateau and the start of growth are found by a hinge fit to ln A: a constant
//     over [t_0, t_b) and a straight line over [t_b, t_end), with t_b chosen to minimise the
//     total squared residual. The plateau level P is the mean of A before t_b (the paper's
//     "horizontal line fitted to the initial period"); the noise power P2 is the mean of A^2.
//  3. The fit window starts where A has grown out of the plateau: the first time from which A
//     stays above onset_factor * P; it ends at the cut of step 1. Both ends can be overridden.
//  4. The fit: Y = A^2 - P2 (the noise of a mode is incoherent with the growing mode, so their
//     powers add and E[Y] = (A0 e^{nt})^2 exactly; subtract_plateau = false fits A^2 itself, the
//     paper's plain fit) against exp(2 ln A0 + 2 n t) by generalised least squares: additive noise
//     on the mode coefficient gives var(Y) proportional to (A0 e^{nt})^2 + P2/2, and the noise is
//     correlated in time as an AR(1) process plus white noise (continuous-time, so uneven frame
//     spacing is fine): corr(lag k) = w rho^k, (w, rho) pooled over all modes' noise-only
//     samples (pooled_noise_correlation), or the AR(1) estimated from the mode's own plateau
//     and standardised residuals (bias-corrected for the length) when that has the larger
//     long-run variance. Standard errors come from the GLS covariance scaled by the whitened
//     residual variance, plus the propagated error of P2. The model is curved in (ln A0, n), so
//     the least-squares rate has a second-order bias of order var(n) / n (positive: +0.1 to
//     +0.3 % under AR(1) noise); it is estimated from the fit's own covariance and taken off
//     (Eq. G6 of docs/theory.md).
//  5. Onset: intersection of the plateau line with the fit, t_on = ln(P_s / A0) / n, with its
//     standard error from the covariance of (ln A0, n) and the error of ln P_s. P_s is the
//     interface's own plateau: sqrt(P2 - N2), the measured noise power less the measurement
//     noise N2 of the mode (in quadrature: the two are incoherent). fit_mode alone sees only the
//     amplitude and uses the measured plateau P; analyse_growth, given the mode's signed
//     components, redoes this step on the plateau's coherent part (coherent_plateau and
//     onset_on_coherent_plateau, mode_fit_steps.hpp; Eq. G7 of docs/theory.md).
// A mode whose amplitude never exceeds min_growth_factor * P, or whose fitted rate is not
// significant (n < min_significance standard errors) or spans less than min_efolds e-folds over
// its window, is reported as NoGrowth (harmonics and noise that cross the plateau late and
// briefly); one whose window has fewer than min_points samples as TooFewPoints. Results, not
// errors.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "fingering/growth/gls.hpp"

namespace fingering::growth {

struct FitOptions {
  double max_amplitude_per_wavelength = 0.4;  ///< window ends before A >= this * lambda
  double onset_factor = 2.0;       ///< window starts once A stays above onset_factor * plateau
  double min_growth_factor = 3.0;  ///< max A / plateau needed to call it growth
  /// Fewest samples in the fit window. Eight: with fewer, the AR(1) correlation and the residual
  /// variance cannot both be estimated and a short burst of noise passes as growth (issue 9's
  /// spurious k_c came from a 5-point window).
  std::size_t min_points = 8;
  double min_significance = 3.0;  ///< n must exceed this many (calibrated) standard errors
  /// n (t1 - t0) over the window must reach this (the amplitude grows e-fold over the window).
  double min_efolds = 1.0;
  bool subtract_plateau = true;  ///< fit A^2 - P2 instead of A^2 (see step 4)
  std::size_t min_plateau_points = 3;
  double max_correlation = 0.98;         ///< cap on the estimated lag-one correlation of the noise
  std::optional<double> window_start_s;  ///< user override of the fit window
  std::optional<double> window_end_s;
};

enum class ModeStatus { kGrew, kNoGrowth, kTooFewPoints };
const char* to_string(ModeStatus s);

/// The error model, for files: "GLS on A^2 - P2, AR(1) noise, + plateau error".
const char* fit_method_description();

/// Fit of one mode. Numbers other than k, plateau and status are meaningful only when
/// status == Grew (they are 0 otherwise; files write them as missing).
struct ModeFit {
  double k_per_m = 0;
  ModeStatus status = ModeStatus::kNoGrowth;
  std::string note;                   ///< why NoGrowth / TooFewPoints, or empty
  double n_per_s = 0;                 ///< growth rate n
  double n_stderr_per_s = 0;          ///< calibrated: sqrt(statistical^2 + plateau^2)
  double n_stderr_white_per_s = 0;    ///< what white noise would give (rho = 0), for comparison
  double n_stderr_plateau_per_s = 0;  ///< the part propagated from the plateau estimate
  /// The second-order (curvature) bias estimated for the fit and taken off n (Eq. G6,
  /// docs/theory.md): n_per_s = least-squares rate - this. A diagnostic.
  double n_bias_correction_per_s = 0;
  /// AR(1) correlation rho of the noise used (per median frame step).
  double noise_correlation = 0;
  /// Correlated fraction w of the noise's variance: corr(lag k) = w rho^k (1: pure AR(1)).
  double noise_correlated_fraction = 1;
  double window_spread_per_s = 0;  ///< max |n' - n| over the alternative windows (onset factor
                                   ///< x 1.5 and / 1.5, end one frame earlier); a diagnostic
  double a0_m = 0;                 ///< A0 in A = A0 exp(n t), m
  double a0_stderr_m = 0;
  double window_start_s = 0;  ///< fit window [t0, t1]
  double window_end_s = 0;
  std::size_t window_points = 0;
  double efolds = 0;     ///< n (t1 - t0)
  double plateau_m = 0;  ///< plateau level P, m
  double plateau_stderr_m = 0;
  double plateau_end_s = 0;     ///< end of the plateau from the hinge fit
  double plateau_power_m2 = 0;  ///< noise power P2 (mean A^2 over the plateau), m^2
  double plateau_power_stderr_m2 = 0;
  /// The interface's own plateau the onset uses: the coherent part (analyse_growth with
  /// components), sqrt(P2 - N2) (the floor above the band, when that is chosen) or the measured
  /// P; noise_floor_m the incoherent rms (or sqrt(N2)) taken out, 0 when none, m.
  double plateau_signal_m = 0;
  double noise_floor_m = 0;
  /// sqrt(F): the detection error frozen in time taken out of the coherent plateau (Eq. G8), m;
  /// 0 when none was estimated.
  double frozen_floor_m = 0;
  double onset_s = 0;  ///< ln(plateau_signal / A0) / n (an upper bound when onset_note says so)
  double onset_stderr_s = 0;
  std::string onset_note;          ///< e.g. the plateau is within the noise floor (an upper bound)
  double ln_a0_n_cov = 0;          ///< cov(ln A0, n) of the fit, 1/s
  double rms_log_residual = 0;     ///< rms of ln(A_c / fit) on the window (goodness of fit)
  bool reached_nonlinear = false;  ///< A reached max_amplitude_per_wavelength * lambda
};

/// Fits one mode. times strictly increasing; amplitude_m >= 0, same length. Samples at or after
/// linear_end_s (the end of the whole interface's linear regime) are not used. noise_correlation:
/// a lower bound for the AR(1) correlation per median frame step, e.g. pooled over all modes by
/// analyse_growth (one mode's own series is too short to estimate a correlation near 1).
ModeFit fit_mode(std::span<const double> time_s,
                 std::span<const double> amplitude_m,
                 double k_per_m,
                 const FitOptions& options = {},
                 std::optional<double> linear_end_s = std::nullopt,
                 std::optional<NoiseCorrelation> noise_correlation = std::nullopt);

}  // namespace fingering::growth
