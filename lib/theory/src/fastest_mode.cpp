#include "fingering/theory/fastest_mode.hpp"

#include <algorithm>
#include <cmath>

#include "dispersion_detail.hpp"
#include "fingering/core/units.hpp"
#include "solvers.hpp"

namespace fingering::theory {

std::string_view max_status_name(MaxStatus status) {
  switch (status) {
    case MaxStatus::kFound:
      return "found";
    case MaxStatus::kNoMaximum:
      return "no_maximum";
    case MaxStatus::kNoConvergence:
      return "no_convergence";
  }
  return "?";
}

double FastestMode::wavelength() const { return found() ? 2.0 * units::kPi / K : 0.0; }

FastestMode fastest_mode(Model model, const Bed& bed) {
  detail::check_model_inputs(model, bed);
  FastestMode out;
  const bool viscous = model_has_viscosity(model) && bed.eta_sum() > 0;
  const double T = model_has_surface_tension(model) ? bed.surface_tension : 0.0;
  if (!viscous && T == 0.0) {
    out.status = MaxStatus::kNoMaximum;
    out.note =
        "inviscid without surface tension: n = sqrt(A g K) grows without bound, so there "
        "is no fastest-growing mode";
    return out;
  }

  // Starting guess: Eq. (12)'s K_c = (g S Δ / (8 (η_H+η_L)²))^(1/3) (exact for Eq. 10, close for
  // Eq. 8) and, with surface tension, the inviscid capillary maximum K = sqrt(gΔ/(3T)). The
  // smaller one lies below the capillary cut-off sqrt(gΔ/T), so n(guess) > 0.
  const double S = bed.density_sum(), D = bed.density_difference();
  double K0 = viscous ? std::cbrt(bed.g * S * D / (8.0 * bed.eta_sum() * bed.eta_sum()))
                      : std::sqrt(bed.g * D / (3.0 * T));
  if (viscous && T > 0) K0 = std::min(K0, std::sqrt(bed.g * D / (3.0 * T)));

  // Minimise f(u) = −n(K0 e^u) in u = ln(K/K0). GSL's Brent minimiser cannot shrink its bracket
  // below ~2 sqrt(ε)|u|, so we run it twice: once from the guess, then re-centred on the first
  // result (|u| ~ 1e-8 there), which leaves only the flatness of the maximum as the limit.
  int evaluations = 0;
  struct Stage {
    bool ok = false;
    double u = 0, f = 0;
  };
  auto stage = [&](double K_centre, double h0) {
    auto f = [&](double u) {
      ++evaluations;
      return -detail::evaluate(model, bed, K_centre * std::exp(u)).n;
    };
    double h = h0;
    double a = -h, m = 0.0, b = h;
    double fa = f(a), fm = f(m), fb = f(b);
    for (int steps = 0; !(fm < fa && fm < fb); ++steps) {
      if (steps > 200 || std::fabs(m) > 200.0 || (fa == fm && fm == fb)) return Stage{};
      h *= 1.5;
      if (fa < fb) {  // n is larger on the left: walk left
        b = m, fb = fm, m = a, fm = fa;
        a = m - h;
        fa = f(a);
      } else {  // walk right
        a = m, fa = fm, m = b, fm = fb;
        b = m + h;
        fb = f(b);
      }
    }
    const auto res = detail::brent_minimum(f, a, m, b, fa, fm, fb, 1e-8, 1e-7, 200);
    return Stage{res.converged, res.x, res.f};
  };
  const Stage first = stage(K0, 0.5);
  if (first.ok) {
    const double K1 = K0 * std::exp(first.u);
    const Stage second = stage(K1, 1e-4);
    if (second.ok) {
      out.K = K1 * std::exp(second.u);
      out.n = -second.f;
    } else {  // keep the first (1e-7-accurate) answer
      out.K = K1;
      out.n = -first.f;
    }
  } else {
    out.status = MaxStatus::kNoConvergence;
    out.note = "could not bracket the maximum of n(K) (flat or monotonic in the range searched)";
  }
  out.evaluations = evaluations;
  return out;
}

}  // namespace fingering::theory
