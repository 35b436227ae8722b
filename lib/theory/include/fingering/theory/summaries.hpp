#pragma once
// What `fingering theory` prints, as typed results: each bundles the formulas one question needs
// (the viscosity a wavelength implies, a dispersion curve, the yield test), so the command only
// parses flags and prints, and other front ends (a report, a script) get the same numbers.
// SI units throughout: λ in m, K in rad/m, η in Pa·s, P in Pa, n in 1/s.
//
// Every function checks that its results are finite and throws InputError "<name> is not finite
// for <inputs> (...)" otherwise: inside the documented input bounds they always are, and this
// keeps it so should a bound be widened ("eta_heavy = -nan" must never be printed). `inputs`
// names what was given, as the caller wants it shown (the CLI passes its flags and values).
//
// **Example**:
//   const auto v = estimate_viscosity(Bed{}, 66.7e-3, 1.0, "lambda 66.7 mm");
//   // v.eq12.mean() ≈ 1.982 Pa·s, v.n_eq8 the growth rate at k_c with that viscosity
#include <optional>
#include <string>
#include <vector>

#include "fingering/theory/bed.hpp"
#include "fingering/theory/dispersion.hpp"
#include "fingering/theory/fastest_mode.hpp"
#include "fingering/theory/viscosity.hpp"

namespace fingering::theory {

/// The granular viscosity implied by a characteristic wavelength, two ways.
struct ViscosityEstimate {
  double lambda_m = 0;  ///< λ_c
  double K_c = 0;       ///< 2π/λ_c, rad/m
  double eta_ratio = 1;
  ViscosityPair eq12;     ///< Eq. (12) inverse
  ViscosityPair eq8;      ///< Eq. (8)'s fastest mode placed at K_c
  double n_eq8 = 0;       ///< n(K_c) by Eq. (8), η from Eq. (12)
  double n_eq10 = 0;      ///< n(K_c) by Eq. (10), η from Eq. (12)
  double n_eq8_eta8 = 0;  ///< n(K_c) by Eq. (8), η from the Eq. (8) maximum
};
ViscosityEstimate estimate_viscosity(const Bed& bed,
                                     double lambda_m,
                                     double eta_ratio,
                                     const std::string& inputs);

/// n(K) of one model at given wavenumbers, and its fastest mode.
struct DispersionCurve {
  Model model = Model::kEq8;
  std::vector<double> K;          ///< rad/m, as given
  std::vector<GrowthRate> rates;  ///< one per K
  FastestMode fastest;
};
DispersionCurve dispersion_curve(Model model,
                                 const Bed& bed,
                                 const std::vector<double>& K,
                                 const std::string& inputs);

/// The yield test of Eqs. (17)–(18) at the interface pressure P, and the pressure where Y = Y_c.
struct YieldEstimate {
  double pressure_pa = 0, lambda_m = 0, mu_s = 0;
  double tau_y = 0;  ///< Eq. (17), Pa
  double Y = 0;      ///< Eq. (18)
  std::optional<double> Y_c;
  double critical_pressure_pa = 0;  ///< where Y = Y_c (0 without Y_c)
  bool fingering_expected() const { return Y_c && Y > *Y_c; }
};
YieldEstimate estimate_yield(const Bed& bed,
                             double pressure_pa,
                             double lambda_m,
                             double mu_s,
                             std::optional<double> Y_c,
                             const std::string& inputs);

}  // namespace fingering::theory
