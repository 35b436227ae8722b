#pragma once
// μ(I) rheology (Eqs. 13–15; Jop, Forterre & Pouliquen 2006), the yield stress τ_y = μ_s P
// (Eq. 17) and the yield parameter Y = (ρ_H − ρ_L) φ g λ_c / τ_y (Eq. 18). SI units.
// Invalid arguments throw InputError naming the quantity and what was expected.
#include <optional>
#include <string>
#include <vector>

#include "fingering/theory/bed.hpp"

namespace fingering::theory {

/// Parameters of the friction law Eq. (15); defaults for glass beads, as in the paper.
struct MuIParams {
  double mu_s = 0.38;  // static friction, tan 20.9°
  double mu_2 = 0.64;  // limiting friction at large I, tan 32.76°
  double I_0 = 0.279;  // inertial-number scale
};

/// Eq. (13): I = γ̇ d / sqrt(P/ρ_p). shear_rate (1/s, >= 0), d (m, > 0), P (Pa, > 0),
/// rho_p (kg/m³, > 0).
double inertial_number(double shear_rate, double d, double pressure, double rho_p);

/// Eq. (15): μ(I) = μ_s + (μ_2 − μ_s)/(I_0/I + 1), I >= 0 (μ(0) = μ_s). Requires
/// 0 < μ_s <= μ_2 and I_0 > 0.
double mu_of_I(double I, const MuIParams& p = {});

/// Eq. (14): τ = μ(I) P (Pa).
double shear_stress(double I, double pressure, const MuIParams& p = {});

/// Eq. (17): τ_y = μ_s P (Pa). P > 0, μ_s > 0.
double yield_stress(double pressure, double mu_s = 0.38);

/// Eq. (18): Y = (ρ_H − ρ_L) φ g λ_c / τ_y with bed's densities, φ and g (validated);
/// lambda_c (m, > 0), tau_y (Pa, > 0).
double yield_parameter(const Bed& bed, double lambda_c, double tau_y);

/// The interface pressure at which Y = Y_c (> 0): P_c = (ρ_H − ρ_L) φ g λ_c / (μ_s Y_c), Pa.
/// Fingering is expected (Y > Y_c) for P < P_c. The paper's Y_c = 15.7 ± 1.98.
double critical_pressure(const Bed& bed, double lambda_c, double Y_c, double mu_s = 0.38);

struct YieldOptions {
  double mu_s = 0.38;       ///< static bulk friction of Eq. (17)
  double Y_c = 15.7;        ///< the paper's critical yield parameter ...
  double Y_c_error = 1.98;  ///< ... and its uncertainty
};

/// Y(t) over a run (Eq. 18, Fig. 12) and the test at the onset of growth.
struct YieldSeries {
  /// False when no snapshot had a pressure or no λ_c is known; `note` says which.
  bool available = false;
  /// Why Y is not available, or the verdict of the onset test.
  std::string note;
  std::vector<double> tau_y_pa;         ///< μ_s P per snapshot; NaN where P is NaN
  std::vector<double> yield_parameter;  ///< Y per snapshot; NaN where P is NaN or !available
  /// Y at the onset, linear in time between the snapshots that have Y (clamped to the first and
  /// last of them); empty without an onset or without Y.
  std::optional<double> yield_at_onset;
};

/// Y(t) = (ρ_H − ρ_L) φ g λ_c / (μ_s P(t)) for the snapshots at `time_s` (increasing) with
/// interface pressures `pressure_pa` (NaN where a snapshot had no contact forces), λ_c in m
/// (<= 0: unknown), and the onset of growth if one was found. Y at the onset is compared with
/// Y_c − its error: at or above it the run is consistent with fingering once Y > Y_c. Throws
/// InputError for a non-positive pressure (as yield_stress) or mismatched lengths.
YieldSeries yield_series(const Bed& bed,
                         const std::vector<double>& time_s,
                         const std::vector<double>& pressure_pa,
                         double lambda_c_m,
                         std::optional<double> onset_s,
                         const YieldOptions& options = {});

}  // namespace fingering::theory
