#pragma once
// Growth analysis of a whole spectrum history A(k, t): every mode fitted (exponential_fit.hpp),
// the characteristic wavenumber k_c (the fastest-growing mode, paper Sec. 3), and whether the
// dominant (largest-amplitude) mode stays the same over k_c's fit window. Shared by the image and
// the particle-dump front ends.
#include <cstddef>
#include <optional>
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
  std::optional<std::size_t> kc_index;  ///< fastest-growing mode that grew; empty if none grew
  /// Per time, the index of the mode with the largest amplitude.
  std::vector<std::size_t> dominant_index;
  /// Fraction of the samples in k_c's fit window at which k_c is also the largest mode.
  double dominant_is_kc_fraction = 0;
  /// True when one mode is the largest at every sample of k_c's fit window.
  bool dominant_constant = false;
  /// First time any mode reached 0.4 of its wavelength (no fit uses later samples), and which.
  std::optional<double> linear_end_s;
  std::optional<std::size_t> nonlinear_mode_index;

  const ModeFit* kc() const { return kc_index ? &modes[*kc_index] : nullptr; }
};

/// Throws InputError when the history is malformed (length mismatch, times not increasing,
/// negative or non-finite amplitudes), naming what is wrong.
GrowthAnalysis analyse_growth(const AmplitudeHistory& history, const FitOptions& options = {});

}  // namespace fingering::growth
