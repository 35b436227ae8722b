#pragma once
// The one analysis path from z(x, t) onward, shared by `fingering images` and `fingering dumps`:
// spectra A(k, t) (lib/spectral), every mode's growth fit, k_c, onset (growth_analysis.hpp), the
// measured dispersion data and the theory comparison (dispersion_fit.hpp, lib/theory).
#include <optional>
#include <string>
#include <vector>

#include "fingering/core/interface_history.hpp"
#include "fingering/growth/dispersion_fit.hpp"
#include "fingering/growth/growth_analysis.hpp"
#include "fingering/spectral/spectrum.hpp"
#include "fingering/theory/bed.hpp"

namespace fingering::growth {

struct AnalysisOptions {
  /// spectrum.basis is used as given unless auto_basis: then wall modes when the bed is bounded
  /// by side walls (InterfaceHistory::periodic_x false: images always), box modes for a periodic
  /// x (docs/theory.md, "Mode basis").
  spectral::SpectrumOptions spectrum;
  bool auto_basis = true;
  /// The linear regime also ends at the first frame where the interface comes within this
  /// fraction of its initial distance to the bottom (z = 0) or to the top of the region (known
  /// once a column reads "no heavy", z = top), or leaves it (more columns without an interface
  /// than in the first frame).
  double edge_margin_fraction = 0.1;
  FitOptions fit;
  KcRules kc;  ///< which grown mode may be k_c (growth_analysis.hpp)
  EtaFitOptions eta_fit;
  theory::Bed bed;  ///< densities, φ, g for the theory comparison (viscosities unused)
  /// Only modes with k <= this are fitted and reported (0 = all the spectrum gives), 1/m.
  double max_k_per_m = 0;
};

struct TheoryComparison {
  bool available = false;  ///< false when no mode grew
  std::string note;
  double lambda_c_m = 0;            ///< 1 / k_c
  double eta_from_lambda_pa_s = 0;  ///< Eq. (12) inverse, η_H = ratio η_L: η_L reported
  /// Its standard error from λ_c's resolution: λ_c is one of a discrete set of modes, so k_c is
  /// known to ±Δk/2 (Δk the mode spacing), taken as uniform: σ_k = Δk/√12; Eq. (12) gives
  /// η ∝ λ^{3/2}.
  double eta_from_lambda_stderr_pa_s = 0;
  EtaFit at_eta_from_lambda;  ///< Eq. (8) with that η at the measured k, residuals
  EtaFit fitted;              ///< Eq. (8) fitted to n(k)
  /// The paper's puzzle in numbers (docs/theory.md): Eq. (8) at k_c with the Eq. (12) η; the η
  /// that puts Eq. (8)'s fastest mode at k_c and the n_max it then gives (Eq. 8's n_max at a
  /// given K_max does not depend on η or φ); the gravity that would make that n_max the measured
  /// n(k_c), g (n_measured / n_max)^2 (n_max scales as sqrt(g) at fixed K_max).
  double eq8_n_at_kc_eta_from_lambda_per_s = 0;
  double eq8_peak_at_kc_eta_pa_s = 0;
  double eq8_peak_at_kc_n_max_per_s = 0;
  double g_eff_to_match_m_s2 = 0;
  std::string puzzle;  ///< the above in one plain sentence
  /// Smooth curves over the measured k range (and a little beyond) for figures.
  std::vector<double> curve_k_per_m;
  std::vector<double> curve_eq8_fit_n_per_s, curve_eq8_lambda_n_per_s,
      curve_chandrasekhar_fit_n_per_s, curve_inviscid_n_per_s;
};

struct InterfaceAnalysis {
  AmplitudeHistory spectra;                 ///< A(k, t), cosine amplitudes in m
  std::vector<double> mean_height_m;        ///< per time
  std::vector<std::size_t> filled_columns;  ///< per time, invalid columns interpolated
  std::string spectrum_description;
  spectral::Basis basis = spectral::Basis::kWallModes;  ///< the basis used (auto resolved)
  /// First time the interface nears or leaves the region's top or bottom (empty: never).
  std::optional<double> edge_end_s;
  GrowthAnalysis growth;
  std::vector<DispersionPoint> dispersion;
  TheoryComparison theory;
};

/// Throws InputError for a history with no frames, mismatched sizes, or a frame where no column
/// has an interface.
InterfaceAnalysis analyse_interfaces(const InterfaceHistory& history,
                                     const AnalysisOptions& options = {});

}  // namespace fingering::growth
