#pragma once
// The steps of fit_mode (exponential_fit.hpp, steps 1-5 of its method), one function each so each
// can be tested on its own: the cut at the end of the linear regime, the plateau (hinge fit and
// noise statistics), the fit window, the GLS growth fit with its propagated errors, and the onset.
#include <cstddef>
#include <optional>
#include <span>

#include "fingering/growth/exponential_fit.hpp"
#include "fingering/growth/gls.hpp"

namespace fingering::growth::steps {

/// Step 1: the series is used on [0, end): end is the first sample with A >= the amplitude limit
/// per wavelength (reached_nonlinear) or at or after linear_end_s, else the series' length.
struct LinearCut {
  std::size_t end = 0;
  bool reached_nonlinear = false;
};
LinearCut cut_linear(std::span<const double> t,
                     std::span<const double> a,
                     double k_per_m,
                     const FitOptions& o,
                     std::optional<double> linear_end_s);

/// Step 2a: the hinge fit on ln A over [0, end): the breakpoint b in [min_plateau, end -
/// min_points] that minimises the squared residual of a constant over [0, b) and a line over
/// [b, end). 0 when [0, end) is too short for both.
std::size_t hinge_breakpoint(std::span<const double> t,
                             std::span<const double> a,
                             std::size_t end,
                             std::size_t min_plateau,
                             std::size_t min_points);

/// Step 2b: the plateau [0, samples): its level P (mean A), noise power P2 (mean A^2), their
/// standard errors for correlated noise, and the noise model the fit starts from.
struct Plateau {
  std::size_t samples = 0;
  double level_m = 0, level_stderr_m = 0;
  double power_m2 = 0, power_stderr_m2 = 0;
  double end_s = 0;  ///< time of the first sample after the plateau (the last sample if none)
  detail::Corr floor;
};
Plateau fit_plateau(std::span<const double> t,
                    std::span<const double> a,
                    std::size_t cut_end,
                    const FitOptions& o,
                    std::optional<NoiseCorrelation> noise_correlation);

/// Step 3: the fit window [begin, end) (sample indices): from the first sample from which A
/// stays above onset_factor * P up to the cut, or the user's window.
struct Window {
  std::size_t begin = 0, end = 0;
  bool user = false;
  std::size_t count() const { return end > begin ? end - begin : 0; }
};
/// The first index i in (plateau_samples, last] from which a[i..last) all exceed factor * level.
std::size_t window_start(std::span<const double> a,
                         double factor,
                         double level,
                         std::size_t plateau_samples,
                         std::size_t last);
Window choose_window(std::span<const double> t,
                     std::span<const double> a,
                     const Plateau& p,
                     std::size_t cut_end,
                     const FitOptions& o);

/// Step 4: the GLS fit on the window, the rate's error propagated from P2 (refits at P2 +- its
/// standard error) and the spread over the alternative windows (onset factor x 1.5 and / 1.5,
/// one sample shorter; not for a user window).
struct Growth {
  detail::Gls gls;
  double n_plateau_err = 0;
  double window_spread = 0;
};
Growth fit_growth(std::span<const double> t,
                  std::span<const double> a,
                  const Plateau& p,
                  const Window& w,
                  std::size_t cut_end,
                  const FitOptions& o);

/// Step 5: the onset t_on = (ln P - ln A0) / n where the plateau level P meets the exponential
/// A0 e^{nt}, and its delta-method standard error from var(ln A0), cov(ln A0, n), var(n) and
/// var(ln P).
struct Onset {
  double onset_s = 0;
  double stderr_s = 0;
};
Onset plateau_onset(double plateau_m,
                    double var_ln_plateau,
                    double ln_a0,
                    double var_ln_a0,
                    double cov_ln_a0_n,
                    double n_per_s,
                    double var_n);

/// Step 5 with the measurement noise taken out of the plateau: P_s^2 = P2 - noise_power (the
/// noise of the detection and the interface's own plateau are incoherent, so their powers add),
/// var(P_s^2) = var(P2) + var(noise_power), and the onset where P_s meets the fit's exponential.
/// When P2 does not exceed the noise power the plateau is the noise floor: the onset is taken at
/// sqrt(P2) and resolved is false (it is then an upper bound).
struct OnsetAboveNoise {
  Onset onset;
  double plateau_signal_m = 0;
  bool resolved = true;
};
OnsetAboveNoise onset_above_noise(const ModeFit& f,
                                  double noise_power_m2,
                                  double noise_power_stderr_m2);

/// The coherent plateau of a mode: its components x_j(t) (j = cos, sin; one for wall modes) over
/// the plateau's samples [0, b) are a frozen perturbation of fixed direction u and amplitude
/// a_i = sqrt(S^2 + f_i) (f_i = A0^2 e^{2 n t_i}, the growth's own rise in the plateau's last
/// samples; `rise_power_m2`, may be empty) plus zero-mean noise. The mean xbar_j has
/// var(xbar_j) = sigma_j^2 g / b, g = 1 + 2 sum_{k<b} (1 - k/b) w rho^k (the noise model
/// corr(lag k) = w rho^k, Eq. G3), so R^2 = sum_j (xbar_j^2 - var(xbar_j)) is unbiased for the
/// squared mean amplitude, and S solves mean_i sqrt(S^2 + f_i) = R. sigma_j^2 is the residual
/// variance about xbar_j a_i / mean(a), scaled by b / (b - g) (the mean takes g of the b samples'
/// variance). var(R^2) = sum_j (4 xbar_j^2 + 2 var(xbar_j)) var(xbar_j) (Gaussian noise),
/// propagated to S^2 through dR/dS. resolved is false when R^2 is not above 2 of its standard
/// errors or S is 0: the plateau is then within the noise (docs/theory.md, G7).
///
/// `floor` is a detection error frozen in time (rendered frames: the grains sit on a lattice
/// fixed in the frame), of power F per mode (the sum over components), estimated from the modes
/// that did not grow (frozen_floor): no statistic of one mode's time series separates it from
/// the frozen perturbation, so it is taken out in expectation, R^2 - F, and the mode's own
/// frozen error, a draw of variance F / (components), is counted as noise of the mean:
/// var(xbar_j) + F_j in var(R^2), plus var(F) (Eq. G8).
/// A detection error frozen in time: its power per mode (summed over the components) and the
/// variance of that estimate; 0, 0: none (Eq. G8).
struct FrozenFloor {
  double power_m2 = 0;
  double power_var_m4 = 0;
  std::size_t modes = 0;  ///< the modes it was estimated from
};

struct CoherentPlateau {
  double power_m2 = 0;  ///< S^2
  double power_stderr_m2 = 0;
  double noise_power_m2 = 0;   ///< sum_j sigma_j^2: the incoherent part
  double frozen_floor_m2 = 0;  ///< F taken out (FrozenFloor::power_m2)
  double mean_power_m2 = 0;    ///< R^2 as estimated (unbiased, may be < 0), F taken out
  /// S^2 for R^2 + 2 s.e.: an upper bound of the frozen power (for an unresolved plateau).
  double upper_power_m2 = 0;
  double effective_samples = 0;  ///< b / g
  bool resolved = false;
};
CoherentPlateau coherent_plateau(std::span<const double> cos_m,
                                 std::span<const double> sin_m,
                                 std::size_t samples,
                                 const NoiseCorrelation& noise,
                                 std::span<const double> rise_power_m2 = {},
                                 const FrozenFloor& floor = {});

/// Step 5 on the coherent plateau: the onset where sqrt(S^2) meets the fit's exponential, with
/// var(ln S) = var(S^2) / (4 S^4) in its error. An unresolved plateau (S^2 within 2 s.e. of 0)
/// gives resolved false and keeps the fit's onset on the measured plateau: an upper bound.
OnsetAboveNoise onset_on_coherent_plateau(const ModeFit& f, const CoherentPlateau& c);

}  // namespace fingering::growth::steps
