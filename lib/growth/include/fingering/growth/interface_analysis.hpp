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
  spectral::SpectrumOptions spectrum;
  FitOptions fit;
  EtaFitOptions eta_fit;
  theory::Bed bed;  ///< densities, φ, g for the theory comparison (viscosities unused)
  /// Only modes with k <= this are fitted and reported (0 = all the spectrum gives), 1/m.
  double max_k_per_m = 0;
};

struct TheoryComparison {
  bool available = false;      ///< false when no mode grew
  std::string note;
  double lambda_c_m = 0;       ///< 1 / k_c
  double eta_from_lambda_pa_s = 0;  ///< Eq. (12) inverse, η_H = ratio η_L: η_L reported
  EtaFit at_eta_from_lambda;   ///< Eq. (8) with that η at the measured k, residuals
  EtaFit fitted;               ///< Eq. (8) fitted to n(k)
};

struct InterfaceAnalysis {
  AmplitudeHistory spectra;    ///< A(k, t), cosine amplitudes in m
  std::vector<double> mean_height_m;  ///< per time
  std::vector<std::size_t> filled_columns;  ///< per time, invalid columns interpolated
  std::string spectrum_description;
  GrowthAnalysis growth;
  std::vector<DispersionPoint> dispersion;
  TheoryComparison theory;
};

/// Throws InputError for a history with no frames, mismatched sizes, or a frame where no column
/// has an interface.
InterfaceAnalysis analyse_interfaces(const InterfaceHistory& history,
                                     const AnalysisOptions& options = {});

}  // namespace fingering::growth
