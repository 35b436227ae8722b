#pragma once
// The two-layer bed that every dispersion relation in this module describes: a heavy granular
// medium (or fluid) on top of a light one, both semi-infinite, in gravity g. SI units throughout.
//
// Every density enters the paper's relations multiplied by the bulk solid fraction φ
// (docs/paper-notes.md): the effective densities are φρ_H and φρ_L. For a fluid–fluid comparison
// set φ = 1.
#include <limits>

namespace fingering::theory {

struct Bed {
  /// Particle density of the heavy (upper) medium, kg/m³ (paper: 6000).
  double rho_heavy = 6000.0;
  /// Particle density of the light (lower) medium, kg/m³ (paper: 2500).
  double rho_light = 2500.0;
  /// Bulk solid fraction, in (0, 1]; 1 means pure fluids (paper: 0.6 from coarse-graining).
  double phi = 0.6;
  /// Gravitational acceleration, m/s² (> 0).
  double g = 9.81;
  /// Dynamic viscosity of the heavy medium η_H, Pa·s (>= 0). NaN = not set: the viscous models
  /// refuse to run until it is set, so a forgotten viscosity is an error, never a silent 0.
  double eta_heavy = std::numeric_limits<double>::quiet_NaN();
  /// Dynamic viscosity of the light medium η_L, Pa·s (>= 0). NaN = not set (see eta_heavy).
  double eta_light = std::numeric_limits<double>::quiet_NaN();
  /// Interfacial (surface) tension T, N/m (>= 0). Zero for granular media; only the Chandrasekhar
  /// and inviscid models include it (the paper's Eqs. 8–10 neglect it).
  double surface_tension = 0.0;

  /// Checks ρ, φ and g: finite, ρ > 0, φ in (0, 1], g > 0, and ρ_H > ρ_L (otherwise the bed is
  /// stable and no mode grows). Throws InputError naming the offending quantity.
  void validate_densities() const;
  /// validate_densities() plus the viscosities (finite, >= 0, both set) and surface tension
  /// (finite, >= 0). Throws InputError naming the offending quantity.
  void validate() const;

  /// Effective densities φρ_H, φρ_L, their sum S and difference Δ (kg/m³).
  double heavy() const { return phi * rho_heavy; }
  double light() const { return phi * rho_light; }
  double density_sum() const { return phi * (rho_heavy + rho_light); }
  double density_difference() const { return phi * (rho_heavy - rho_light); }
  /// Atwood number A = (ρ_H − ρ_L)/(ρ_H + ρ_L) (φ cancels).
  double atwood() const { return (rho_heavy - rho_light) / (rho_heavy + rho_light); }
  /// η_H + η_L, Pa·s.
  double eta_sum() const { return eta_heavy + eta_light; }
};

/// A bed with both viscosities set to eta (Pa·s), everything else from `base`.
Bed with_viscosity(Bed base, double eta);
/// A bed with η_H and η_L set, everything else from `base`.
Bed with_viscosities(Bed base, double eta_heavy, double eta_light);

}  // namespace fingering::theory
