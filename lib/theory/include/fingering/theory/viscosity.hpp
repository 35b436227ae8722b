#pragma once
// Granular viscosity from the characteristic wavelength, and the viscosity correlation of
// ref. [26]. SI units: λ in m, K in rad/m, η in Pa·s.
//
// Eq. (12): λ_c = 2π (8(η_H+η_L)² / (φ²(ρ_H² − ρ_L²) g))^(1/3) follows from Eq. (10), which
// depends on η_H + η_L only; so Eq. (12) holds for any ratio η_H/η_L, and its inverse gives the
// sum, split by the ratio. With the paper's inputs (λ_c = 66.7 mm, φ = 0.6, ρ 6000/2500 kg/m³,
// g = 9.81 m/s²) it gives η = 1.982 Pa·s; the paper quotes 1.95 (rounding of its inputs).
//
// **Example**:
//   auto v = eta_from_lambda_eq12(Bed{}, 66.7e-3);        // v.eta_heavy == v.eta_light ≈ 1.982
//   auto w = eta_from_kc_eq8(Bed{}, 2 * pi / 66.7e-3);    // Eq. (8)'s maximum at k_c
#include "fingering/theory/bed.hpp"

namespace fingering::theory {

struct ViscosityPair {
  double eta_heavy = 0.0;  // η_H, Pa·s
  double eta_light = 0.0;  // η_L, Pa·s
  int evaluations = 0;     // growth-rate evaluations spent (eta_from_kc_eq8 only)
  double mean() const { return 0.5 * (eta_heavy + eta_light); }
};

/// Eq. (12) forward: λ_c (m) from bed.eta_heavy + bed.eta_light (> 0). Validates `bed`.
double lambda_from_eta_eq12(const Bed& bed);

/// Eq. (12) inverse: the viscosities whose Eq. (12) wavelength is lambda_c (m, > 0), with
/// η_H/η_L = eta_ratio (> 0; 1 means η_H = η_L). Uses bed's densities, φ and g; its viscosities
/// are ignored. Throws InputError naming lambda_c or eta_ratio when they are not finite and > 0.
ViscosityPair eta_from_lambda_eq12(const Bed& bed, double lambda_c, double eta_ratio = 1.0);

/// The inverse through the full Eq. (8): viscosities (ratio eta_ratio) such that the maximum of
/// Eq. (8)'s n(K) lies at K_c (rad/m, > 0). Bracketed root finding in ln η (GSL Brent) on
/// ln K_max(η) − ln K_c, which decreases monotonically with η (K_max ∝ η^(−2/3) by dimensional
/// analysis). Accuracy ~1e-7 relative. Cost: ~10 fastest_mode() calls (~0.1 ms).
ViscosityPair eta_from_kc_eq8(const Bed& bed, double K_c, double eta_ratio = 1.0);

/// Eq. (11) as corrected in docs/paper-notes.md: K_c = φ(ρ_H − ρ_L) g / (4 n(K_c) (η_H+η_L)),
/// obtained by setting dn/dK = 0 in Eq. (10). Holds at Eq. (10)'s maximum; n in 1/s.
double eq11_kc(const Bed& bed, double n_at_kc);
/// Eq. (11) as printed, with (φρ_H + φρ_L) in the numerator. Kept only to show the erratum: it
/// does not hold at Eq. (10)'s maximum (it is off by S/Δ = (ρ_H+ρ_L)/(ρ_H−ρ_L)).
double eq11_kc_as_printed(const Bed& bed, double n_at_kc);

/// Coefficients of the viscosity correlation of ref. [26]: η_eff = η_air exp(k0 + k1 γ̇ + k2 φ).
struct ViscosityCorrelation {
  double eta_air = 1.8e-5;  // Pa·s
  double k0 = 2.0;
  double k1 = -1.78;  // s (multiplies γ̇ in 1/s)
  double k2 = 20.20;
};

/// η_eff (Pa·s) at shear rate γ̇ (1/s, finite, >= 0) and solid fraction φ (in (0, 1]).
/// The paper's γ̇ ≈ n(k_c) = 1.67 1/s, φ = 0.6 gives 1.25 Pa·s. Throws InputError naming
/// shear_rate or phi.
double eta_correlation(double shear_rate, double phi, const ViscosityCorrelation& c = {});

}  // namespace fingering::theory
