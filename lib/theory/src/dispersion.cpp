#include "fingering/theory/dispersion.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <sstream>
#include <string>

#include "dispersion_detail.hpp"
#include "fingering/core/error.hpp"
#include "solvers.hpp"

namespace fingering::theory {

std::string_view model_name(Model model) {
  switch (model) {
    case Model::kEq8:
      return "eq8";
    case Model::kEq10:
      return "eq10";
    case Model::kInviscid:
      return "inviscid";
    case Model::kChandrasekhar:
      return "chandrasekhar";
  }
  return "?";
}

Model parse_model(std::string_view text, std::string_view what) {
  for (Model m : {Model::kEq8, Model::kEq10, Model::kInviscid, Model::kChandrasekhar}) {
    if (text == model_name(m)) return m;
  }
  throw InputError(std::string(what) +
                   ": expected one of eq8, eq10, inviscid, chandrasekhar, got '" +
                   std::string(text) + "'");
}

bool model_has_surface_tension(Model model) {
  return model == Model::kInviscid || model == Model::kChandrasekhar;
}

bool model_has_viscosity(Model model) { return model != Model::kInviscid; }

std::string_view status_name(RootStatus status) {
  switch (status) {
    case RootStatus::kConverged:
      return "converged";
    case RootStatus::kClosedForm:
      return "closed_form";
    case RootStatus::kStable:
      return "stable";
    case RootStatus::kNoConvergence:
      return "no_convergence";
  }
  return "?";
}

namespace detail {

// ---------------------------------------------------------------------------------------------
// Eq. (8)–(9). With a = φρ_H, b = φρ_L, S = a + b, Δ = a − b:
//   [−gΔK + S n²] M + 4nK = 0,
//   M = 1/(η_H K + sqrt(η_L² K² + b n η_L)) + 1/(η_L K + sqrt(η_H² K² + a n η_H)).
// Dividing by M > 0 gives the form we solve, free of cancellation between huge terms:
//   R(n) = S n² + 4 K W(n) n − gΔK = 0,   W = 1/M  ("viscous resistance", Pa·s/m).
// Both terms on the left are positive, so at the root they sum to gΔK and |R|/(gΔK) is a clean
// relative residual. W(n) increases with n, hence R is strictly increasing on n > 0: one root.
//
// Bracket. Solving the quadratic with W frozen at W(n') gives Φ(n') = 2gΔK / (4KW(n') +
// sqrt(16K²W(n')² + 4SgΔK)), decreasing in n'. Eq. (10) is Φ(0) (W(0) = K(η_H+η_L)/2), and
//   n₈ <= Φ(0) = n₁₀  (because W(n₈) >= W(0)),   n₈ >= Φ(n₁₀)  (because W(n₈) <= W(n₁₀)).
// So [Φ(n₁₀), n₁₀] brackets the root; it is tight (tiny for large η, where n ≈ gΔ/(2K(η_H+η_L)),
// and for small η, where n → sqrt(AgK)), and both ends are positive, so a purely relative
// tolerance works over the whole range η 1e-3…1e3 Pa·s, k 1e-4…1 mm⁻¹ and beyond.
// ---------------------------------------------------------------------------------------------

Eq8Terms::Eq8Terms(const Bed& bed, double K_)
    : a(bed.heavy()),
      b(bed.light()),
      S(bed.density_sum()),
      drive(bed.g * bed.density_difference() * K_),
      eta_h(bed.eta_heavy),
      eta_l(bed.eta_light),
      K(K_) {}

double Eq8Terms::W(double n) const {
  // sqrt(η²K² + ρ n η) written as sqrt(η (ηK² + ρ n)) so that η = 0 gives exactly 0.
  const double P = eta_h * K + std::sqrt(eta_l * (eta_l * K * K + b * n));
  const double Q = eta_l * K + std::sqrt(eta_h * (eta_h * K * K + a * n));
  if (P <= 0 || Q <= 0) return 0.0;  // η_H = η_L = 0: M infinite, inviscid
  return P * Q / (P + Q);
}

double Eq8Terms::residual(double n) const { return S * n * n + 4.0 * K * W(n) * n - drive; }

double Eq8Terms::quadratic_root(double w) const {
  // Positive root of S n² + 4KW n − gΔK = 0 in the form without cancellation; hypot avoids
  // overflow of 16K²W².
  return 2.0 * drive / (4.0 * K * w + std::hypot(4.0 * K * w, 2.0 * std::sqrt(S * drive)));
}

GrowthRate solve_eq8(const Bed& bed, double K) {
  const Eq8Terms t(bed, K);
  GrowthRate out;
  if (bed.eta_sum() == 0.0) {  // Eq. (8) with η = 0 is the inviscid relation exactly
    out.n = t.quadratic_root(0.0);
    out.status = RootStatus::kClosedForm;
    return out;
  }
  const double hi = t.quadratic_root(t.W(0.0));  // Eq. (10): an upper bound
  const double lo = t.quadratic_root(t.W(hi));   // a lower bound
  const double r_lo = t.residual(lo);
  const double r_hi = t.residual(hi);
  out.evaluations = 2;
  // Mathematically r_lo <= 0 <= r_hi. A sign the other way can only be round-off, which means
  // that end is already a root to working precision.
  if (r_lo >= 0 || !(lo < hi)) {
    out.n = lo;
  } else if (r_hi <= 0) {
    out.n = hi;
  } else {
    const auto res = detail::brent_root(
        [&t](double n) { return t.residual(n); }, lo, hi, r_lo, r_hi, 0.0, 4.0 * DBL_EPSILON, 100);
    out.n = res.x;
    out.evaluations += res.evaluations;
    if (!res.converged) out.status = RootStatus::kNoConvergence;
  }
  out.relative_residual = std::fabs(t.residual(out.n)) / t.drive;
  return out;
}

GrowthRate solve_eq10(const Bed& bed, double K) {
  // Eq. (10): n² + 2 (η_H+η_L)/(φρ_H+φρ_L) K² n − gK (φρ_H−φρ_L)/(φρ_H+φρ_L) = 0, i.e. the
  // quadratic above with W = W(0) = K(η_H+η_L)/2.
  const Eq8Terms t(bed, K);
  GrowthRate out;
  out.n = t.quadratic_root(0.5 * K * bed.eta_sum());
  out.status = RootStatus::kClosedForm;
  return out;
}

GrowthRate solve_inviscid(const Bed& bed, double K) {
  // n² = K (gΔ − T K²) / S; T = 0 gives n = sqrt(A g K).
  GrowthRate out;
  out.status = RootStatus::kClosedForm;
  const double net = bed.g * bed.density_difference() - bed.surface_tension * K * K;
  if (net <= 0) {
    out.status = RootStatus::kStable;
    out.n = 0.0;
    return out;
  }
  out.n = std::sqrt(K * net / bed.density_sum());
  return out;
}

// ---------------------------------------------------------------------------------------------
// Chandrasekhar (1961) §94, two semi-infinite viscous fluids, fluid 1 below (light), fluid 2
// above (heavy), α_j = ρ_j/(ρ₁+ρ₂), ν_j = μ_j/ρ_j, q_j = sqrt(K² + n/ν_j):
//   −[(gK/n²)(α₁ − α₂ + K²T/(g(ρ₁+ρ₂))) + 1](α₂q₁ + α₁q₂ − K) − 4Kα₁α₂
//   + (4K²/n)(α₁ν₁ − α₂ν₂)[α₂q₁ − α₁q₂ + K(α₁ − α₂)]
//   + (4K³/n²)(α₁ν₁ − α₂ν₂)² (q₁ − K)(q₂ − K) = 0.
// We multiply by n²/(q₁q₂) and write it with t_j = 1/q_j and c_j = (q_j − K)/q_j, evaluated as
// (n/ν_j)/(q_j(q_j + K)) (no cancellation when ν is large and q_j → K):
//   T1 = −(n² − n_T²)(α₂c₁t₂ + α₁c₂t₁)      [α₂q₁ + α₁q₂ − K = α₂(q₁−K) + α₁(q₂−K)]
//   T2 = −4Kα₁α₂ n² t₁t₂
//   T3 = 4K² n d (α₂c₁t₂ − α₁c₂t₁)            [α₂q₁ − α₁q₂ + K(α₁−α₂) = α₂(q₁−K) − α₁(q₂−K)]
//   T4 = 4K³ d² c₁c₂,   d = α₁ν₁ − α₂ν₂ = (μ₁ − μ₂)/(ρ₁+ρ₂),  n_T² = K(gΔ − TK²)/S.
// Every term stays finite for ν_j → 0 (t_j = 0, c_j = 1) and for n → 0. All densities × φ.
// ---------------------------------------------------------------------------------------------

ChandrasekharTerms::ChandrasekharTerms(const Bed& bed, double K_)
    : K(K_),
      alpha1(bed.light() / bed.density_sum()),
      alpha2(bed.heavy() / bed.density_sum()),
      nu1(bed.eta_light / bed.light()),
      nu2(bed.eta_heavy / bed.heavy()),
      d((bed.eta_light - bed.eta_heavy) / bed.density_sum()),
      nT2(K_ * (bed.g * bed.density_difference() - bed.surface_tension * K_ * K_) /
          bed.density_sum()) {}

ChandrasekharTerms::Sum ChandrasekharTerms::terms(double n) const {
  auto qc = [&](double nu, double& t, double& c) {
    if (nu == 0.0) {
      t = 0.0;
      c = 1.0;
      return;
    }
    const double s = n / nu;
    const double q = std::sqrt(K * K + s);
    t = 1.0 / q;
    c = s / (q * (q + K));
  };
  double t1 = 0, c1 = 0, t2 = 0, c2 = 0;
  qc(nu1, t1, c1);
  qc(nu2, t2, c2);
  const double nT = std::sqrt(nT2);
  const double e = alpha2 * c1 * t2 + alpha1 * c2 * t1;
  const double T1 = -(n - nT) * (n + nT) * e;
  const double T2 = -4.0 * K * alpha1 * alpha2 * n * n * t1 * t2;
  const double T3 = 4.0 * K * K * n * d * (alpha2 * c1 * t2 - alpha1 * c2 * t1);
  const double T4 = 4.0 * K * K * K * d * d * c1 * c2;
  // Scale: the moduli of the pieces before they cancel, so that the relative residual measures
  // round-off of the evaluation (T1's own factor n² − n_T² is small near the inviscid limit).
  const double scale = (n * n + nT2) * e + std::fabs(T2) +
                       4.0 * K * K * n * std::fabs(d) * (alpha2 * c1 * t2 + alpha1 * c2 * t1) +
                       std::fabs(T4);
  return {T1 + T2 + T3 + T4, scale};
}

GrowthRate solve_chandrasekhar(const Bed& bed, double K) {
  if (bed.eta_sum() == 0.0) return solve_inviscid(bed, K);  // the formula's ν → 0 limit
  GrowthRate out;
  const ChandrasekharTerms t(bed, K);
  if (!(t.nT2 > 0)) {  // T K² >= gΔ: surface tension holds every mode
    out.status = RootStatus::kStable;
    out.n = 0.0;
    return out;
  }
  // The unstable root lies in (0, n_T]; the residual is > 0 for n → 0⁺ (T1 ~ n_T² c, c ~ n,
  // dominates). Start the lower end at half the high-viscosity estimate (which bounds the root
  // from above for T = 0) and step down until the residual is positive. This uses nothing from
  // Eq. (8), so comparing the two is a real check.
  double hi = std::sqrt(t.nT2);
  double r_hi = t.terms(hi).value;
  out.evaluations = 1;
  if (r_hi >= 0) {  // only for ν → 0, where the root sits at n_T to round-off
    out.n = hi;
  } else {
    const double n_visc = (bed.g * bed.density_difference() - bed.surface_tension * K * K) /
                          (2.0 * K * bed.eta_sum());
    double lo = 0.5 * std::min(hi, n_visc);
    double r_lo = t.terms(lo).value;
    ++out.evaluations;
    while (r_lo <= 0 && lo > 1e-300) {
      hi = lo;
      r_hi = r_lo;
      lo *= 0.125;
      r_lo = t.terms(lo).value;
      ++out.evaluations;
    }
    if (r_lo <= 0) {
      out.status = RootStatus::kNoConvergence;
      out.n = lo;
    } else if (r_hi == 0) {
      out.n = hi;
    } else {
      const auto res = detail::brent_root([&t](double n) { return t.terms(n).value; },
                                          lo,
                                          hi,
                                          r_lo,
                                          r_hi,
                                          0.0,
                                          4.0 * DBL_EPSILON,
                                          200);
      out.n = res.x;
      out.evaluations += res.evaluations;
      if (!res.converged) out.status = RootStatus::kNoConvergence;
    }
  }
  const auto s = t.terms(out.n);
  out.relative_residual = s.scale > 0 ? std::fabs(s.value) / s.scale : 0.0;
  return out;
}

void check_wavenumber(double K) {
  if (!(std::isfinite(K) && K > 0)) {
    std::ostringstream msg;
    msg << "K = " << K << " rad/m: expected a finite angular wavenumber > 0";
    throw InputError(msg.str());
  }
}

void check_model_inputs(Model model, const Bed& bed) {
  if (model == Model::kInviscid) {
    bed.validate_densities();
    if (!(std::isfinite(bed.surface_tension) && bed.surface_tension >= 0)) {
      std::ostringstream msg;
      msg << "surface_tension = " << bed.surface_tension << ": expected a surface tension >= 0 N/m";
      throw InputError(msg.str());
    }
    return;
  }
  bed.validate();
  if (!model_has_surface_tension(model) && bed.surface_tension != 0.0) {
    throw InputError(std::string("surface_tension: the ") + std::string(model_name(model)) +
                     " model has no surface tension (use chandrasekhar or inviscid)");
  }
}

GrowthRate evaluate(Model model, const Bed& bed, double K) {
  switch (model) {
    case Model::kEq8:
      return solve_eq8(bed, K);
    case Model::kEq10:
      return solve_eq10(bed, K);
    case Model::kInviscid:
      return solve_inviscid(bed, K);
    case Model::kChandrasekhar:
      return solve_chandrasekhar(bed, K);
  }
  return {};
}

}  // namespace detail

GrowthRate growth_rate(Model model, const Bed& bed, double K) {
  detail::check_model_inputs(model, bed);
  detail::check_wavenumber(K);
  return detail::evaluate(model, bed, K);
}

std::vector<GrowthRate> growth_rates(Model model, const Bed& bed, std::span<const double> K) {
  detail::check_model_inputs(model, bed);
  std::vector<GrowthRate> out;
  out.reserve(K.size());
  for (double k : K) {
    detail::check_wavenumber(k);
    out.push_back(detail::evaluate(model, bed, k));
  }
  return out;
}

double eq8_relative_residual(const Bed& bed, double K, double n) {
  bed.validate();
  detail::check_wavenumber(K);
  // Evaluated in the printed form (8)–(9), not through W, so that it checks the solver's algebra.
  const double a = bed.heavy(), b = bed.light();
  const double M = 1.0 / (bed.eta_heavy * K + std::sqrt(bed.eta_light * bed.eta_light * K * K +
                                                        b * n * bed.eta_light)) +
                   1.0 / (bed.eta_light * K +
                          std::sqrt(bed.eta_heavy * bed.eta_heavy * K * K + a * n * bed.eta_heavy));
  const double drive = bed.g * bed.density_difference() * K;
  const double F = (-drive + bed.density_sum() * n * n) * M + 4.0 * n * K;
  return std::fabs(F) / (drive * M);
}

double chandrasekhar_relative_residual(const Bed& bed, double K, double n) {
  bed.validate();
  detail::check_wavenumber(K);
  const auto s = detail::ChandrasekharTerms(bed, K).terms(n);
  return s.scale > 0 ? std::fabs(s.value) / s.scale : 0.0;
}

}  // namespace fingering::theory
