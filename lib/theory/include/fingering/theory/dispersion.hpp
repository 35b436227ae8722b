#pragma once
// Dispersion relations n(K) of the two-layer Rayleigh–Taylor problem: growth rate n (1/s) of an
// interface perturbation cos(Kx) with angular wavenumber K = 2πk (rad/m; k in cycles per metre).
//
// Models (equation numbers of Liu et al., docs/theory.md):
//   Eq8           the implicit relation Eqs. (8)–(9) (= (A19)–(A20)), separate η_H and η_L,
//                 solved by bracketed root finding (GSL Brent).
//   Eq10          the simplified relation Eq. (10) (ρn ≪ ηK²): positive root of a quadratic.
//   Inviscid      n = sqrt(A g K), with surface tension n = sqrt(K (gΔ − T K²) / S).
//   Chandrasekhar the exact relation for two semi-infinite viscous fluids (Chandrasekhar 1961,
//                 §94), optional surface tension; without it Eq. (8) agrees to round-off.
// S = φ(ρ_H + ρ_L), Δ = φ(ρ_H − ρ_L) (every density multiplied by φ).
//
// Cost (measured, docs/theory.md): one Eq8 evaluation is a Brent solve on a bracket derived from
// Eq. (10) — 7 residual evaluations of two square roots each on average (at most 11), about
// 0.4 µs including validation; Chandrasekhar about 0.75 µs; Eq10 and Inviscid are closed forms
// (~0.1 µs, mostly validation). Thread-safe: no shared state, no GSL error handler involved
// (every GSL precondition is checked before the call).
//
// **Example**:
//   fingering::theory::Bed bed;                       // the paper's densities, φ = 0.6
//   bed = fingering::theory::with_viscosity(bed, 1.98);
//   auto r = growth_rate(Model::kEq8, bed, 2 * pi * 15.0);   // k = 0.015 mm⁻¹ = 15 m⁻¹
//   // r.n ≈ 12.4 1/s, r.status == RootStatus::kConverged
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fingering/theory/bed.hpp"

namespace fingering::theory {

enum class Model { kEq8, kEq10, kInviscid, kChandrasekhar };

/// "eq8", "eq10", "inviscid", "chandrasekhar".
std::string_view model_name(Model model);
/// Inverse of model_name; throws InputError("<what>: expected one of eq8, eq10, inviscid,
/// chandrasekhar, got '<text>'").
Model parse_model(std::string_view text, std::string_view what);
/// True for the models that take a surface tension (Inviscid, Chandrasekhar).
bool model_has_surface_tension(Model model);
/// True for the models that use η_H and η_L (all but Inviscid).
bool model_has_viscosity(Model model);

enum class RootStatus {
  kConverged,      // bracketed root found to ~4 ulp
  kClosedForm,     // explicit formula (Eq10, Inviscid, or a viscous model with η_H = η_L = 0)
  kStable,         // no unstable mode at this K (surface tension: T K² >= gΔ); n = 0
  kNoConvergence,  // iteration limit hit; n is the best bracket midpoint (never seen in tests)
};
std::string_view status_name(RootStatus status);

/// One point of a dispersion relation.
struct GrowthRate {
  double n = 0.0;  // growth rate, 1/s (0 when Stable)
  RootStatus status = RootStatus::kConverged;
  int evaluations = 0;  // residual evaluations spent (0 for closed forms)
  /// |residual| / scale at n. Eq8: |S n² + 4 K n/M − gΔK| / (gΔK), i.e. Eq. (8) divided by M,
  /// relative to the buoyancy term gφ(ρ_H−ρ_L)K. Chandrasekhar: |Σ terms| / Σ|pieces| (see
  /// chandrasekhar_relative_residual).
  /// Closed forms: 0.
  double relative_residual = 0.0;
};

/// n(K) for one angular wavenumber K > 0 (rad/m). Validates `bed` (throws InputError) and
/// throws InputError when K is not finite and > 0, or when T > 0 is given to Eq8/Eq10.
GrowthRate growth_rate(Model model, const Bed& bed, double K);

/// n(K) for many K (validates once).
std::vector<GrowthRate> growth_rates(Model model, const Bed& bed, std::span<const double> K);

/// Eq. (8) residual relative to the buoyancy term: |(S n² − gΔK) M + 4nK| / (gΔK M). Zero at a
/// root; independent of the solver (used by tests and by callers that want to check a value).
double eq8_relative_residual(const Bed& bed, double K, double n);

/// Chandrasekhar's §94 relation (fluid 1 = light below, fluid 2 = heavy above) multiplied by
/// n² q₁⁻¹ q₂⁻¹ so that it stays finite for ν → 0 and n → 0, relative to the sum of the moduli of
/// its pieces before they cancel (n²·e + n_T²·e + |T2| + |T3| + |T4| in the notation of
/// dispersion.cpp).
double chandrasekhar_relative_residual(const Bed& bed, double K, double n);

}  // namespace fingering::theory
