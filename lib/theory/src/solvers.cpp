#include "solvers.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>

#include <cmath>
#include <memory>
#include <new>

#include "fingering/core/error.hpp"

namespace fingering::theory::detail {
namespace {

struct Callback {
  const std::function<double(double)>* f;
  int evaluations = 0;
};

double trampoline(double x, void* params) {
  auto* cb = static_cast<Callback*>(params);
  ++cb->evaluations;
  return (*cb->f)(x);
}

struct RootDeleter {
  void operator()(gsl_root_fsolver* s) const { gsl_root_fsolver_free(s); }
};
struct MinDeleter {
  void operator()(gsl_min_fminimizer* s) const { gsl_min_fminimizer_free(s); }
};

}  // namespace

RootResult brent_root(const std::function<double(double)>& f,
                      double lo,
                      double hi,
                      double f_lo,
                      double f_hi,
                      double epsabs,
                      double epsrel,
                      int max_iterations) {
  FINGERING_ASSERT(lo < hi && std::isfinite(f_lo) && std::isfinite(f_hi) &&
                       ((f_lo < 0 && f_hi > 0) || (f_lo > 0 && f_hi < 0)),
                   "brent_root needs a sign change over [lo, hi]");
  std::unique_ptr<gsl_root_fsolver, RootDeleter> solver(
      gsl_root_fsolver_alloc(gsl_root_fsolver_brent));
  if (!solver) throw std::bad_alloc();
  Callback cb{&f};
  gsl_function fn{&trampoline, &cb};
  // gsl_root_fsolver_set evaluates f at both ends again (two extra evaluations, counted); the
  // precondition check above means it cannot fail.
  gsl_root_fsolver_set(solver.get(), &fn, lo, hi);
  RootResult result;
  for (int i = 0; i < max_iterations; ++i) {
    gsl_root_fsolver_iterate(solver.get());
    result.x = gsl_root_fsolver_root(solver.get());
    const double a = gsl_root_fsolver_x_lower(solver.get());
    const double b = gsl_root_fsolver_x_upper(solver.get());
    if (gsl_root_test_interval(a, b, epsabs, epsrel) == GSL_SUCCESS) {
      result.converged = true;
      break;
    }
  }
  result.evaluations = cb.evaluations;
  return result;
}

MinResult brent_minimum(const std::function<double(double)>& f,
                        double a,
                        double m,
                        double b,
                        double f_a,
                        double f_m,
                        double f_b,
                        double epsabs,
                        double epsrel,
                        int max_iterations) {
  FINGERING_ASSERT(a < m && m < b && f_m < f_a && f_m < f_b,
                   "brent_minimum needs an interior point below both ends");
  std::unique_ptr<gsl_min_fminimizer, MinDeleter> minimizer(
      gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent));
  if (!minimizer) throw std::bad_alloc();
  Callback cb{&f};
  gsl_function fn{&trampoline, &cb};
  gsl_min_fminimizer_set_with_values(minimizer.get(), &fn, m, f_m, a, f_a, b, f_b);
  MinResult result{m, f_m, 0, false};
  for (int i = 0; i < max_iterations; ++i) {
    gsl_min_fminimizer_iterate(minimizer.get());
    result.x = gsl_min_fminimizer_x_minimum(minimizer.get());
    result.f = gsl_min_fminimizer_f_minimum(minimizer.get());
    const double lo = gsl_min_fminimizer_x_lower(minimizer.get());
    const double hi = gsl_min_fminimizer_x_upper(minimizer.get());
    if (gsl_min_test_interval(lo, hi, epsabs, epsrel) == GSL_SUCCESS) {
      result.converged = true;
      break;
    }
  }
  result.evaluations = cb.evaluations;
  return result;
}

}  // namespace fingering::theory::detail
