#pragma once
// Growth of one mode: plateau, exponential fit window, A = A0 exp(n t), onset (paper Sec. 3,
// Fig. 5 and Fig. 12).
//
// The method, for the amplitude series A(t) of one wavenumber k:
//  1. Exponential growth is only expected while A < 0.4 lambda = 0.4 / k (Taylor's criterion as
//     used by the paper); the series is cut at the first time A reaches it.
//  2. The noise plateau and the start of growth are found by a hinge fit to ln A: a constant
//     over [t_0, t_b) and a straight line over [t_b, t_end), with t_b chosen to minimise the
//     total squared residual. The plateau level P is the mean of A before t_b (the paper's
//     "horizontal line fitted to the initial period").
//  3. The fit window starts where A has grown out of the plateau: the first time from which A
//     stays above onset_factor * P; it ends at the cut of step 1. Both ends can be overridden.
//  4. A = A0 exp(n t) is fitted on the window by nonlinear least squares (GSL multifit_nlinear,
//     Levenberg-Marquardt, parameters ln A0 and n, started from the log-linear regression);
//     standard errors from the covariance scaled by the residual variance chi^2 / (N - 2).
//     By default the plateau is first removed in quadrature, A_c = sqrt(A^2 - P^2): the
//     measurement noise of a mode is incoherent with the growing mode, so their powers add, and
//     a pure exponential fitted to A itself is biased low when the window spans few e-folds
//     (6-8 % for 2 e-folds). subtract_plateau = false gives the paper's plain fit.
//  5. Onset: intersection of the plateau line with the fit, t_on = ln(P / A0) / n.
// A mode whose amplitude never exceeds min_growth_factor * P, or whose fitted rate is not
// significant (n < min_significance standard errors) or spans less than min_efolds e-folds over
// its window, is reported as NoGrowth (harmonics and noise that cross the plateau late and
// briefly); one whose window has fewer than min_points samples as TooFewPoints. Results, not
// errors.
#include <cstddef>
#include <optional>
#include <span>
#include <string>

namespace fingering::growth {

struct FitOptions {
  double max_amplitude_per_wavelength = 0.4;  ///< window ends before A >= this * lambda
  double onset_factor = 2.0;       ///< window starts once A stays above onset_factor * plateau
  double min_growth_factor = 3.0;  ///< max A / plateau needed to call it growth
  std::size_t min_points = 5;      ///< fewest samples in the fit window
  double min_significance = 3.0;   ///< n must exceed this many standard errors
  double min_efolds = 1.0;         ///< n (t1 - t0) over the window must reach this
  bool subtract_plateau = true;    ///< fit sqrt(A^2 - P^2) instead of A (see step 4)
  std::size_t min_plateau_points = 3;
  /// End of the linear regime for the whole interface (set by analyse_growth: the first time any
  /// mode reaches max_amplitude_per_wavelength of its wavelength; after that, mode coupling
  /// makes harmonics grow). Samples after it are not fitted.
  std::optional<double> linear_end_s;
  std::optional<double> window_start_s;  ///< user override of the fit window
  std::optional<double> window_end_s;
};

enum class ModeStatus { Grew, NoGrowth, TooFewPoints };
const char* to_string(ModeStatus s);

/// Fit of one mode. Numbers other than k, plateau and status are meaningful only when
/// status == Grew (they are 0 otherwise; files write them as missing).
struct ModeFit {
  double k_per_m = 0;
  ModeStatus status = ModeStatus::NoGrowth;
  std::string note;              ///< why NoGrowth / TooFewPoints, or empty
  double n_per_s = 0;            ///< growth rate n
  double n_stderr_per_s = 0;
  double a0_m = 0;               ///< A0 in A = A0 exp(n t), m
  double a0_stderr_m = 0;
  double window_start_s = 0;     ///< fit window [t0, t1]
  double window_end_s = 0;
  std::size_t window_points = 0;
  double plateau_m = 0;          ///< plateau level P, m
  double plateau_end_s = 0;      ///< end of the plateau from the hinge fit
  double onset_s = 0;            ///< ln(P / A0) / n
  double rms_log_residual = 0;   ///< rms of ln(A / fit) on the window (goodness of fit)
  bool reached_nonlinear = false;  ///< A reached max_amplitude_per_wavelength * lambda
};

/// Fits one mode. times strictly increasing; amplitude_m >= 0, same length.
ModeFit fit_mode(std::span<const double> time_s, std::span<const double> amplitude_m,
                 double k_per_m, const FitOptions& options = {});

}  // namespace fingering::growth
