#pragma once
// Private: thin RAII wrappers over GSL's Brent root finder and Brent minimiser.
//
// GSL's default error handler aborts the process. We never install another handler (that would
// be process-wide state); instead every precondition GSL checks (a sign change over the bracket,
// an interior minimum, finite function values) is established before the call, so GSL never
// reports an error.
#include <functional>

namespace fingering::theory::detail {

struct RootResult {
  double x = 0.0;
  int evaluations = 0;
  bool converged = false;
};

/// Root of f on [lo, hi] with f(lo) and f(hi) of opposite sign (the caller has checked, and passes
/// the values it computed so they are not recomputed). Stops when the bracket is narrower than
/// epsabs + epsrel·min(|lo|, |hi|), or f is exactly 0. f must return finite values on [lo, hi].
RootResult brent_root(const std::function<double(double)>& f,
                      double lo,
                      double hi,
                      double f_lo,
                      double f_hi,
                      double epsabs,
                      double epsrel,
                      int max_iterations);

struct MinResult {
  double x = 0.0;
  double f = 0.0;
  int evaluations = 0;
  bool converged = false;
};

/// Minimum of f on [a, b] given an interior m with f(m) < f(a) and f(m) < f(b) (caller checked).
/// Stops when the bracket is narrower than epsabs + epsrel·min(|lo|, |hi|); epsrel must exceed
/// 2·sqrt(ε) ≈ 3e-8, the floor of GSL's Brent step.
MinResult brent_minimum(const std::function<double(double)>& f,
                        double a,
                        double m,
                        double b,
                        double f_a,
                        double f_m,
                        double f_b,
                        double epsabs,
                        double epsrel,
                        int max_iterations);

}  // namespace fingering::theory::detail
