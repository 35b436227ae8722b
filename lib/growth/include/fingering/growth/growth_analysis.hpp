#pragma once
// Growth analysis of a whole spectrum history A(k, t): every mode fitted (exponential_fit.hpp),
// the characteristic wavenumber k_c (the fastest mode whose growth is significant, paper Sec. 3),
// its neighbours, and whether the dominant (largest-amplitude) mode agrees with it. Shared by the
// image and the particle-dump front ends.
//
// k_c is an independent mode of the linear regime: of the modes with status Grew (their rate
// exceeds min_significance calibrated standard errors over a window of at least min_points
// samples and min_efolds e-foldings, FitOptions), those that are
//  - not a harmonic: k ~ h k_i (within one mode spacing) with n ~ h n_i (within harmonic_sigmas
//    combined standard errors), h = 2 or 3, of a mode i that grew and is larger at the end of the
//    linear regime (a nonlinear harmonic a_h ~ a_i^h grows at h n_i);
//  - not late: their growth is not seen only in the last late_fraction of the linear regime
//    (a short burst as the interface nears the region's edge or the regime's end);
//  - inside the band: the cluster of such modes (split where k jumps by more than band_gap_ratio)
//    that holds the largest of them;
// the fastest, ranked by n - 2 s.e. (the fastest with confidence). The linear regime of the whole
// interface ends at the first of: any mode reaching max_amplitude_per_wavelength of its
// wavelength (mode coupling then feeds harmonics), and `edge_end_s` (from the interface: it nears
// the top or bottom of the region).
//
// The onset is taken where the fit's exponential meets the interface's own plateau: with the
// modes' signed components known (AmplitudeHistory::cos_m, sin_m), the coherent part of the
// plateau, |mean component|^2 less the variance of that mean (steps::coherent_plateau); the
// incoherent noise (detection, fluctuations), which biases the measured plateau and so the onset
// late, averages out of it. A detection error frozen in time does not: its level, the coherent
// power of the nearest modes that did not grow, is taken out too (frozen_floor, Eq. G8).
//
// The measurement noise N2 of a mode is estimated as the median power of the modes above the
// grown band that did not grow (detection noise white in x is the same in every mode); with
// KcRules::onset_above_noise_floor it is taken out of the plateau's power in quadrature before
// the onsets (exponential_fit.hpp, step 5).
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "fingering/growth/exponential_fit.hpp"

namespace fingering::growth {

/// A(k, t): amplitude_m[mode][time], m; times strictly increasing, s.
struct AmplitudeHistory {
  std::vector<double> time_s;
  std::vector<double> k_per_m;
  std::vector<std::vector<double>> amplitude_m;
  /// Optional: each mode's signed components [mode][time] (spectral::Spectrum::cos_m, sin_m;
  /// sin_m all zero or empty for wall modes). Empty when only amplitudes are known: the onset
  /// then uses the plateau as measured.
  std::vector<std::vector<double>> cos_m, sin_m;
};

/// The k_c rules' parameters (see above).
struct KcRules {
  int max_harmonic_order = 3;
  double harmonic_sigmas = 2.0;
  double late_fraction = 0.2;
  double band_gap_ratio = 2.0;
  std::size_t min_noise_modes = 3;  ///< fewest modes above the band to estimate the noise floor
  /// Take the noise floor out of the plateaus before the onsets (onset_above_noise). Off by
  /// default: measured on the synthetic frames, the power of the modes above the band is not the
  /// detection noise inside it (docs/calibration.md, "The onset"), so the floor is reported
  /// (noise_floor) but not applied.
  bool onset_above_noise_floor = false;
  /// The onset from the coherent plateau (steps::coherent_plateau): the mean of the mode's signed
  /// components over its plateau, less the variance of that mean, measures the interface's own
  /// (frozen) perturbation without the incoherent noise. Needs AmplitudeHistory::cos_m; takes
  /// precedence over onset_above_noise_floor. Calibrated in docs/calibration.md ("The onset").
  bool onset_coherent_plateau = true;
  /// Take a detection error frozen in time out of the coherent plateau (Eq. G8): its power per
  /// mode is the mean coherent power of the `frozen_floor_modes` modes nearest in k that did not
  /// grow, over the same plateau samples (at least min_noise_modes of them, else none).
  bool onset_frozen_floor = true;
  std::size_t frozen_floor_modes = 6;
};

/// Why a mode that grew is not a candidate for k_c.
enum class KcExclusion { kNone, kHarmonic, kLate, kOutsideBand };

struct ModeRole {
  KcExclusion exclusion = KcExclusion::kNone;
  std::optional<std::size_t> harmonic_of;  ///< the mode i it is a harmonic of
  int harmonic_order = 0;                  ///< h: k ~ h k_i, n ~ h n_i
};

/// The measurement noise power per mode, subtracted from the plateaus before the onset.
struct NoiseFloor {
  bool known = false;
  double power_m2 = 0;
  double power_stderr_m2 = 0;
  std::size_t modes = 0;  ///< modes it was estimated from
  std::string note;       ///< why not known
};

struct GrowthAnalysis {
  std::vector<ModeFit> modes;           ///< one per k, in the order of k_per_m
  std::optional<std::size_t> kc_index;  ///< fastest significant mode; empty if none grew
  /// Per time, the index of the mode with the largest amplitude.
  std::vector<std::size_t> dominant_index;
  /// Fraction of the samples in k_c's fit window at which k_c is also the largest mode.
  double dominant_is_kc_fraction = 0;
  /// True when one mode is the largest at every sample of k_c's fit window.
  bool dominant_constant = false;
  /// The mode that is largest most often over k_c's window (empty if nothing grew).
  std::optional<std::size_t> dominant_in_window_index;
  /// True when that mode is not k_c: the fastest significant rate and the largest amplitude
  /// point at different modes, so k_c deserves a second look.
  bool dominant_disagrees = false;
  /// End of the linear regime of the interface (no fit uses later samples), why, and which mode
  /// reached 0.4 lambda when that was the reason.
  std::optional<double> linear_end_s;
  std::string linear_end_reason;
  std::optional<std::size_t> nonlinear_mode_index;
  /// Time correlation of the noise (AR(1) rho per median frame step and its share w of the
  /// variance), pooled over the noise-only segments of all modes (a floor for every mode's fit).
  NoiseCorrelation noise_correlation;

  /// Per mode (as modes): whether and why a mode that grew is not a k_c candidate.
  std::vector<ModeRole> roles;
  /// The band of grown modes k_c lies in, [first, last] in 1/m (0, 0 when none grew).
  std::pair<double, double> band_k_per_m{0.0, 0.0};
  NoiseFloor noise_floor;
  /// Why there is no k_c although modes grew (all excluded), or empty.
  std::string kc_note;

  /// "grew", "no growth", "too few points", "harmonic of k = 0.03 1/mm (h = 2)", "late (growth
  /// only at the end of the linear regime)", "grew (outside the band)": what files and reports
  /// call mode m.
  std::string mode_label(std::size_t m) const;
  /// True when mode m grew and is an independent mode of the linear regime (not a harmonic, not
  /// late): the modes of n(k).
  bool independent(std::size_t m) const;

  const ModeFit* kc() const { return kc_index ? &modes[*kc_index] : nullptr; }
  /// k_c's neighbours in k (index - 1, index + 1), where they exist.
  std::vector<std::size_t> kc_neighbours() const;
};

/// The k_c rule in one sentence, for files and reports.
const char* kc_rule_description();

/// Throws InputError when the history is malformed (length mismatch, times not increasing,
/// negative or non-finite amplitudes), naming what is wrong.
GrowthAnalysis analyse_growth(const AmplitudeHistory& history,
                              const FitOptions& options = {},
                              std::optional<double> edge_end_s = std::nullopt,
                              const std::string& edge_reason = "",
                              const KcRules& rules = {});

}  // namespace fingering::growth
