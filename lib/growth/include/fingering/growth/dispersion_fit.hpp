#pragma once
// Measured dispersion data n(k) against theory (paper Sec. 3A, Fig. 6): fit the granular viscosity
// η to the measured growth rates with Eq. (8) (NLopt), and invert Eq. (12) from the measured
// characteristic wavelength; both are reported with the residuals so a user sees whether theory and
// data agree (paper-notes: with the paper's numbers they do not, and the toolkit must show it).
#include <cstddef>
#include <string>
#include <vector>

#include "fingering/growth/growth_analysis.hpp"
#include "fingering/theory/bed.hpp"

namespace fingering::growth {

struct DispersionPoint {
  double k_per_m = 0;  ///< cycles per metre
  double n_per_s = 0;
  double n_stderr_per_s = 0;
};

/// The modes that grew, in order of k.
std::vector<DispersionPoint> dispersion_data(const GrowthAnalysis& analysis);

struct EtaFitOptions {
  double eta_ratio = 1.0;  ///< η_H / η_L held fixed during the fit (1: η_H = η_L)
  double eta_min_pa_s = 1e-5;
  double eta_max_pa_s = 1e5;
  /// Floor on each point's error as a fraction of its rate, so a noise-free point does not get an
  /// infinite weight.
  double min_relative_error = 0.01;
};

struct EtaFit {
  bool ok = false;
  std::string note;  ///< why not ok, or a warning (e.g. at a bound)
  double eta_heavy_pa_s = 0;
  double eta_light_pa_s = 0;
  double eta_stderr_pa_s = 0;  ///< fitted only: standard error of eta_light (see fit_eta_eq8)
  double chi2 = 0;             ///< sum of squared normalised residuals
  /// chi2 / dof: dof = points for a given eta (evaluate_eq8: nothing is fitted), points - 1 for
  /// the fitted eta (0 when dof is 0).
  double chi2_reduced = 0;
  std::size_t dof = 0;
  std::vector<double> model_n_per_s;   ///< Eq. (8) at each measured k with the fitted η
  std::vector<double> residual_per_s;  ///< measured - model
};

/// Weighted least squares of Eq. (8) to the points over log η (a scan, then NLopt BOBYQA).
/// `bed` supplies densities, φ and g; its viscosities are ignored. Standard error of η from the
/// curvature of χ² in ln η (Δχ² = 1), scaled by sqrt(χ²/dof) when that exceeds 1 (the points
/// scatter more than their errors say, e.g. because Eq. 8 does not describe them).
EtaFit fit_eta_eq8(const std::vector<DispersionPoint>& points,
                   const theory::Bed& bed,
                   const EtaFitOptions& options = {});

/// Eq. (8) growth rates at the measured k for a given η (η_H = ratio * η_L), and residuals.
EtaFit evaluate_eq8(const std::vector<DispersionPoint>& points,
                    const theory::Bed& bed,
                    double eta_light_pa_s,
                    double eta_ratio,
                    double min_relative_error = 0.01);

}  // namespace fingering::growth
