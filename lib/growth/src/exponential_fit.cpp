#include "fingering/growth/exponential_fit.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "fingering/core/error.hpp"

namespace fingering::growth {

const char* to_string(ModeStatus s) {
  switch (s) {
    case ModeStatus::Grew:
      return "grew";
    case ModeStatus::NoGrowth:
      return "no growth";
    case ModeStatus::TooFewPoints:
      return "too few points";
  }
  return "?";
}

namespace {

struct Line {
  double intercept = 0, slope = 0, sse = 0;
};

Line fit_line(std::span<const double> x, std::span<const double> y) {
  const auto n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  Line l;
  const double d = n * sxx - sx * sx;
  l.slope = d != 0 ? (n * sxy - sx * sy) / d : 0.0;
  l.intercept = (sy - l.slope * sx) / n;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = y[i] - (l.intercept + l.slope * x[i]);
    l.sse += r * r;
  }
  return l;
}

struct FitData {
  std::span<const double> t;
  std::span<const double> a;
};

// Residuals r_i = A0 exp(n t_i) - A_i with parameters p = (ln A0, n).
int residual_f(const gsl_vector* p, void* data, gsl_vector* f) {
  const auto* d = static_cast<const FitData*>(data);
  const double c = gsl_vector_get(p, 0), n = gsl_vector_get(p, 1);
  for (std::size_t i = 0; i < d->t.size(); ++i) {
    gsl_vector_set(f, i, std::exp(c + n * d->t[i]) - d->a[i]);
  }
  return GSL_SUCCESS;
}

int residual_df(const gsl_vector* p, void* data, gsl_matrix* J) {
  const auto* d = static_cast<const FitData*>(data);
  const double c = gsl_vector_get(p, 0), n = gsl_vector_get(p, 1);
  for (std::size_t i = 0; i < d->t.size(); ++i) {
    const double model = std::exp(c + n * d->t[i]);
    gsl_matrix_set(J, i, 0, model);
    gsl_matrix_set(J, i, 1, d->t[i] * model);
  }
  return GSL_SUCCESS;
}

struct ExpFit {
  bool converged = false;
  double c = 0, n = 0, c_err = 0, n_err = 0;
};

// Nonlinear least squares of A = exp(c + n t) on linear amplitudes, as the paper fits
// "an exponential function" to A(t).
ExpFit fit_exponential(std::span<const double> t, std::span<const double> a, double c0,
                       double n0) {
  ExpFit out;
  const std::size_t N = t.size();
  FitData data{t, a};
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = residual_f;
  fdf.df = residual_df;
  fdf.fvv = nullptr;
  fdf.n = N;
  fdf.p = 2;
  fdf.params = &data;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w =
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, N, 2);
  FINGERING_ASSERT(w != nullptr, "gsl_multifit_nlinear_alloc");
  double x0[2] = {c0, n0};
  gsl_vector_view x = gsl_vector_view_array(x0, 2);
  gsl_multifit_nlinear_init(&x.vector, &fdf, w);
  int info = 0;
  const int status = gsl_multifit_nlinear_driver(200, 1e-12, 1e-12, 1e-12, nullptr, nullptr,
                                                 &info, w);
  const gsl_vector* p = gsl_multifit_nlinear_position(w);
  out.c = gsl_vector_get(p, 0);
  out.n = gsl_vector_get(p, 1);
  out.converged = (status == GSL_SUCCESS) && std::isfinite(out.c) && std::isfinite(out.n);
  if (out.converged && N > 2) {
    gsl_matrix* covar = gsl_matrix_alloc(2, 2);
    gsl_matrix* J = gsl_multifit_nlinear_jac(w);
    gsl_multifit_nlinear_covar(J, 0.0, covar);
    double chisq = 0;
    gsl_blas_ddot(gsl_multifit_nlinear_residual(w), gsl_multifit_nlinear_residual(w), &chisq);
    const double s2 = chisq / static_cast<double>(N - 2);
    out.c_err = std::sqrt(std::max(0.0, gsl_matrix_get(covar, 0, 0) * s2));
    out.n_err = std::sqrt(std::max(0.0, gsl_matrix_get(covar, 1, 1) * s2));
    gsl_matrix_free(covar);
  }
  gsl_multifit_nlinear_free(w);
  return out;
}

}  // namespace

ModeFit fit_mode(std::span<const double> t, std::span<const double> a, double k_per_m,
                 const FitOptions& o) {
  FINGERING_ASSERT(t.size() == a.size(), "time and amplitude series differ in length");
  FINGERING_ASSERT(k_per_m > 0, "wavenumber must be positive");
  ModeFit fit;
  fit.k_per_m = k_per_m;
  const std::size_t N = t.size();
  const std::size_t min_pts = std::max<std::size_t>(o.min_points, 3);
  const std::size_t min_plateau = std::max<std::size_t>(o.min_plateau_points, 1);
  if (N < min_plateau + min_pts) {
    fit.status = ModeStatus::TooFewPoints;
    fit.note = "only " + std::to_string(N) + " samples; need at least " +
               std::to_string(min_plateau + min_pts);
    return fit;
  }

  // 1. Cut at the first sample with A >= 0.4 lambda.
  const double limit = o.max_amplitude_per_wavelength / k_per_m;
  std::size_t end = N;
  for (std::size_t i = 0; i < N; ++i) {
    if (a[i] >= limit) {
      end = i;
      fit.reached_nonlinear = true;
      break;
    }
    if (o.linear_end_s && t[i] >= *o.linear_end_s) {
      end = i;
      break;
    }
  }

  // 2. Hinge fit on ln A over [0, end).
  const double floor_a = std::numeric_limits<double>::min();
  std::vector<double> loga(end);
  for (std::size_t i = 0; i < end; ++i) loga[i] = std::log(std::max(a[i], floor_a));
  std::size_t best_b = 0;
  double best_sse = std::numeric_limits<double>::infinity();
  if (end >= min_plateau + min_pts) {
    // O(N^2) over breakpoints: N is the number of frames (hundreds), cheap beside decoding.
    for (std::size_t b = min_plateau; b + min_pts <= end; ++b) {
      double mean = 0;
      for (std::size_t i = 0; i < b; ++i) mean += loga[i];
      mean /= static_cast<double>(b);
      double sse = 0;
      for (std::size_t i = 0; i < b; ++i) sse += (loga[i] - mean) * (loga[i] - mean);
      const Line l = fit_line(t.subspan(b, end - b), std::span<const double>(loga).subspan(b));
      sse += l.sse;
      if (sse < best_sse) {
        best_sse = sse;
        best_b = b;
      }
    }
  }
  if (best_b == 0) {
    // Too little left below 0.4 lambda for a plateau and a growth phase.
    best_b = std::min<std::size_t>(min_plateau, N);
  }
  double plateau = 0;
  for (std::size_t i = 0; i < best_b; ++i) plateau += a[i];
  plateau /= static_cast<double>(best_b);
  fit.plateau_m = plateau;
  fit.plateau_end_s = t[std::min(best_b, N - 1)];

  double max_a = 0;
  for (std::size_t i = 0; i < N; ++i) max_a = std::max(max_a, a[i]);
  if (!(plateau > 0) || max_a < o.min_growth_factor * plateau) {
    fit.status = ModeStatus::NoGrowth;
    fit.note = "amplitude stays within " + std::to_string(o.min_growth_factor) +
               " x its plateau";
    return fit;
  }

  // 3. Fit window.
  std::size_t w0 = end, w1 = end;  // [w0, w1)
  if (o.window_start_s || o.window_end_s) {
    const double ts = o.window_start_s.value_or(t.front());
    const double te = o.window_end_s.value_or(t.back());
    w0 = N;
    w1 = 0;
    for (std::size_t i = 0; i < N; ++i) {
      if (t[i] >= ts && t[i] <= te) {
        w0 = std::min(w0, i);
        w1 = std::max(w1, i + 1);
      }
    }
    if (w0 >= w1) w0 = w1 = 0;
  } else {
    const double threshold = o.onset_factor * plateau;
    std::size_t i = end;
    while (i > best_b && a[i - 1] > threshold) --i;
    w0 = i;
    w1 = end;
  }
  const std::size_t count = w1 > w0 ? w1 - w0 : 0;
  if (count < min_pts) {
    fit.status = ModeStatus::TooFewPoints;
    fit.note = "fit window has " + std::to_string(count) + " samples below 0.4 lambda; need " +
               std::to_string(min_pts) + " (record faster, or start earlier)";
    if (count > 0) {
      fit.window_start_s = t[w0];
      fit.window_end_s = t[w1 - 1];
    }
    return fit;
  }
  const auto tw = t.subspan(w0, count);
  std::vector<double> corrected(a.begin() + static_cast<std::ptrdiff_t>(w0),
                                a.begin() + static_cast<std::ptrdiff_t>(w0 + count));
  if (o.subtract_plateau) {
    for (double& v : corrected) v = std::sqrt(std::max(v * v - plateau * plateau, 0.0));
  }
  const std::span<const double> aw(corrected);

  // 4. Log-linear start, then nonlinear least squares on A.
  std::vector<double> lw(count);
  for (std::size_t i = 0; i < count; ++i) lw[i] = std::log(std::max(aw[i], floor_a));
  const Line start = fit_line(tw, lw);
  const ExpFit e = fit_exponential(tw, aw, start.intercept, start.slope);
  if (!e.converged || !(e.n > 0)) {
    fit.status = ModeStatus::NoGrowth;
    fit.note = e.converged ? "fitted rate is not positive" : "exponential fit did not converge";
    return fit;
  }
  fit.status = ModeStatus::Grew;
  fit.n_per_s = e.n;
  fit.n_stderr_per_s = e.n_err;
  fit.a0_m = std::exp(e.c);
  fit.a0_stderr_m = fit.a0_m * e.c_err;
  fit.window_start_s = tw.front();
  fit.window_end_s = tw.back();
  fit.window_points = count;
  // 5. Onset: the plateau line meets the exponential.
  fit.onset_s = (std::log(plateau) - e.c) / e.n;
  double rms = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double r = lw[i] - (e.c + e.n * tw[i]);
    rms += r * r;
  }
  fit.rms_log_residual = std::sqrt(rms / static_cast<double>(count));
  const double efolds = e.n * (tw.back() - tw.front());
  if (e.n < o.min_significance * e.n_err || efolds < o.min_efolds) {
    fit.status = ModeStatus::NoGrowth;
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "rate %.3g +- %.2g 1/s over %.2g e-folds is not a clear exponential growth",
                  e.n, e.n_err, efolds);
    fit.note = buf;
  }
  return fit;
}

}  // namespace fingering::growth
