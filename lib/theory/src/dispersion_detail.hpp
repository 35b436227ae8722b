#pragma once
// Private: the residual forms behind growth_rate(), shared with fastest_mode.cpp and
// viscosity.cpp (which validate once and then evaluate many times).
#include "fingering/theory/bed.hpp"
#include "fingering/theory/dispersion.hpp"

namespace fingering::theory::detail {

/// Eq. (8)–(9) divided by M: R(n) = S n² + 4 K W(n) n − gΔK, W = 1/M.
struct Eq8Terms {
  Eq8Terms(const Bed& bed, double K);
  double W(double n) const;
  double residual(double n) const;
  /// Positive root of S n² + 4 K w n − gΔK = 0.
  double quadratic_root(double w) const;

  double a, b, S, drive, eta_h, eta_l, K;
};

/// Chandrasekhar §94 × n²/(q₁q₂), as four finite terms.
struct ChandrasekharTerms {
  ChandrasekharTerms(const Bed& bed, double K);
  struct Sum {
    double value;  // T1 + T2 + T3 + T4
    double scale;  // |T1| + |T2| + |T3| + |T4|
  };
  Sum terms(double n) const;

  double K, alpha1, alpha2, nu1, nu2, d, nT2;
};

GrowthRate solve_eq8(const Bed& bed, double K);
GrowthRate solve_eq10(const Bed& bed, double K);
GrowthRate solve_inviscid(const Bed& bed, double K);
GrowthRate solve_chandrasekhar(const Bed& bed, double K);

/// Validation shared by every entry point (throws InputError).
void check_model_inputs(Model model, const Bed& bed);
void check_wavenumber(double K);
/// growth_rate() without validation.
GrowthRate evaluate(Model model, const Bed& bed, double K);

}  // namespace fingering::theory::detail
