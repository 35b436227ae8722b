#pragma once
// Growth analysis of a whole spectrum history A(k, t): every mode fitted (exponential_fit.hpp),
// the characteristic wavenumber k_c (the fastest mode whose growth is significant, paper Sec. 3),
// its neighbours, and whether the dominant (largest-amplitude) mode agrees with it. Shared by the
// image and the particle-dump front ends.
//
// k_c is the fastest of the modes with status Grew, i.e. whose rate exceeds min_significance
// calibrated standard errors over a window of at least min_points samples and min_efolds
// e-foldings (FitOptions), ranked by n - 2 s.e. (the fastest with confidence). The linear regime of
// the whole interface ends at the first of: any mode reaching max_amplitude_per_wavelength of its
// wavelength (mode coupling then feeds harmonics), and `edge_end_s` (from the interface: it nears
// the top or bottom of the region).
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "fingering/growth/exponential_fit.hpp"

namespace fingering::growth {

/// A(k, t): amplitude_m[mode][time], m; times strictly increasing, s.
struct AmplitudeHistory {
  std::vector<double> time_s;
  std::vector<double> k_per_m;
  std::vector<std::vector<double>> amplitude_m;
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

  const ModeFit* kc() const { return kc_index ? &modes[*kc_index] : nullptr; }
  /// k_c's neighbours in k (index - 1, index + 1), where they exist.
  std::vector<std::size_t> kc_neighbours() const;
};

/// Throws InputError when the history is malformed (length mismatch, times not increasing,
/// negative or non-finite amplitudes), naming what is wrong.
GrowthAnalysis analyse_growth(const AmplitudeHistory& history,
                              const FitOptions& options = {},
                              std::optional<double> edge_end_s = std::nullopt,
                              const std::string& edge_reason = "");

}  // namespace fingering::growth
