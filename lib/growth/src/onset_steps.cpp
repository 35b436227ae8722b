// The onset steps of a mode fit (mode_fit_steps.hpp, steps 5 and 6): where the fitted
// exponential leaves the plateau, on the measured plateau less the noise floor, or on the
// plateau's coherent part (docs/theory.md, Eqs. G6-G8). Apart from exponential_fit.cpp, which
// fits the plateau, the window and the rate these steps start from.
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "fingering/growth/exponential_fit.hpp"
#include "fingering/growth/mode_fit_steps.hpp"

namespace fingering::growth::steps {

Onset plateau_onset(double plateau_m,
                    double var_ln_plateau,
                    double ln_a0,
                    double var_ln_a0,
                    double cov_ln_a0_n,
                    double n_per_s,
                    double var_n) {
  Onset o;
  o.onset_s = (std::log(plateau_m) - ln_a0) / n_per_s;
  const double ton = o.onset_s;
  const double v = (var_ln_a0 + ton * ton * var_n + 2 * ton * cov_ln_a0_n + var_ln_plateau) /
                   (n_per_s * n_per_s);
  o.stderr_s = std::sqrt(std::max(0.0, v));
  return o;
}

OnsetAboveNoise onset_above_noise(const ModeFit& f,
                                  double noise_power_m2,
                                  double noise_power_stderr_m2) {
  OnsetAboveNoise out;
  const double p2 = f.plateau_power_m2;
  double s2 = p2 - noise_power_m2;
  double var_s2 = f.plateau_power_stderr_m2 * f.plateau_power_stderr_m2 +
                  noise_power_stderr_m2 * noise_power_stderr_m2;
  if (!(s2 > 0)) {
    out.resolved = false;
    s2 = p2;
    var_s2 = f.plateau_power_stderr_m2 * f.plateau_power_stderr_m2;
  }
  out.plateau_signal_m = std::sqrt(s2);
  // ln P_s = ln(P_s^2) / 2: var(ln P_s) = var(P_s^2) / (4 P_s^4).
  const double var_ln = var_s2 / (4 * s2 * s2);
  const double var_c = f.a0_m > 0 ? std::pow(f.a0_stderr_m / f.a0_m, 2) : 0.0;
  out.onset = plateau_onset(out.plateau_signal_m,
                            var_ln,
                            std::log(f.a0_m),
                            var_c,
                            f.ln_a0_n_cov,
                            f.n_per_s,
                            f.n_stderr_per_s * f.n_stderr_per_s);
  return out;
}

CoherentPlateau coherent_plateau(std::span<const double> cos_m,
                                 std::span<const double> sin_m,
                                 std::size_t samples,
                                 const NoiseCorrelation& noise,
                                 std::span<const double> rise_power_m2,
                                 const FrozenFloor& floor) {
  CoherentPlateau out;
  const std::size_t b = std::min(samples, cos_m.size());
  if (b < 3) return out;
  const auto bd = static_cast<double>(b);
  // g: b var(mean) / sigma^2 for corr(lag k) = w rho^k.
  double g = 1.0;
  double rk = 1.0;
  for (std::size_t k = 1; k < b; ++k) {
    rk *= noise.rho;
    if (rk < 1e-12) break;
    g += 2.0 * (1.0 - static_cast<double>(k) / bd) * noise.correlated_fraction * rk;
  }
  g = std::min(g, bd - 1.0);  // at least one sample's worth of variance left about the mean
  const bool two = sin_m.size() >= b;
  double mean[2] = {0, 0};
  for (std::size_t i = 0; i < b; ++i) {
    mean[0] += cos_m[i] / bd;
    if (two) mean[1] += sin_m[i] / bd;
  }
  const double r_mean = std::hypot(mean[0], mean[1]);
  auto f = [&](std::size_t i) {
    return i < rise_power_m2.size() ? std::max(0.0, rise_power_m2[i]) : 0.0;
  };
  // The frozen amplitude S whose mean amplitude over the plateau, mean sqrt(S^2 + f_i), is R
  // (the growth's own rise f_i = A0^2 e^{2 n t_i} in the plateau's last samples); 0 when even
  // S = 0 gives more.
  auto solve = [&](double r) {
    double lo = 0, hi = std::max(r, 0.0);
    double at_zero = 0;
    for (std::size_t i = 0; i < b; ++i) at_zero += std::sqrt(f(i)) / bd;
    if (!(r > at_zero)) return 0.0;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      double m = 0;
      for (std::size_t i = 0; i < b; ++i) m += std::sqrt(mid * mid + f(i)) / bd;
      (m < r ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  double s_amp = r_mean, r2 = 0, var_r2 = 0, noise_power = 0;
  // The frozen floor per component (Eq. G8): the mode's own frozen error is one draw of it.
  const double floor_j = floor.power_m2 / (two ? 2.0 : 1.0);
  const double floor_var_j = std::max(0.0, floor_j);
  // Residuals about the model xbar_j a_i / mean a, a_i = sqrt(S^2 + f_i): three passes, S from
  // the previous one.
  for (int pass = 0; pass < 3; ++pass) {
    r2 = 0;
    var_r2 = 0;
    noise_power = 0;
    // The model's shape a_i / mean a, scaled to the data's own mean (no bias from S's error).
    double a_mean = 0;
    for (std::size_t i = 0; i < b; ++i) a_mean += std::sqrt(s_amp * s_amp + f(i)) / bd;
    for (int comp = 0; comp < (two ? 2 : 1); ++comp) {
      const std::span<const double> x = comp == 0 ? cos_m : sin_m;
      double ss = 0;
      for (std::size_t i = 0; i < b; ++i) {
        const double shape = a_mean > 0 ? std::sqrt(s_amp * s_amp + f(i)) / a_mean : 1.0;
        const double e = x[i] - mean[comp] * shape;
        ss += e * e;
      }
      const double sigma2 = ss / (bd - g);
      const double v = sigma2 * g / bd;
      r2 += mean[comp] * mean[comp] - v;
      noise_power += sigma2;
      const double vf = v + floor_var_j;
      var_r2 += (4.0 * mean[comp] * mean[comp] + 2.0 * vf) * vf;
    }
    if (floor.power_m2 != 0 || floor.power_var_m4 != 0) {
      r2 -= floor.power_m2;
      var_r2 += floor.power_var_m4;
    }
    s_amp = solve(std::sqrt(std::max(0.0, r2)));
  }
  out.noise_power_m2 = noise_power;
  out.frozen_floor_m2 = floor.power_m2;
  out.mean_power_m2 = r2;
  out.power_m2 = s_amp * s_amp;
  // dR/dS = mean S / sqrt(S^2 + f_i); var(R) = var(R^2) / (4 R^2); var(S^2) = 4 S^2 var(S).
  double slope = 0;
  for (std::size_t i = 0; i < b; ++i) {
    slope += s_amp > 0 ? s_amp / std::sqrt(s_amp * s_amp + f(i)) / bd : 0.0;
  }
  const double var_r = r2 > 0 ? var_r2 / (4 * r2) : 0.0;
  const double var_s = slope > 0 ? var_r / (slope * slope) : 0.0;
  out.power_stderr_m2 = std::sqrt(4 * out.power_m2 * var_s);
  // Resolved: R^2 above 2 s.e., and the mean worth at least 8 independent samples (b / g >= 8);
  // with fewer the slow noise's own mean is not known well enough (its variance rests on the
  // pooled (w, rho) alone), measured: under AR(1) noise with tau 0.4-1 s the few plateaus
  // resolved with b / g of 1-4 had onsets 0.2-0.5 s off (docs/calibration.md).
  out.effective_samples = bd / g;
  out.resolved = r2 > 2.0 * std::sqrt(var_r2) && s_amp > 0 && out.effective_samples >= 8.0;
  const double s_up = solve(std::sqrt(std::max(0.0, r2) + 2.0 * std::sqrt(var_r2)));
  out.upper_power_m2 = s_up * s_up;
  return out;
}

OnsetAboveNoise onset_on_coherent_plateau(const ModeFit& f, const CoherentPlateau& c) {
  OnsetAboveNoise out;
  if (!(f.a0_m > 0)) {
    out.resolved = false;
    out.plateau_signal_m = f.plateau_signal_m;
    out.onset = {f.onset_s, f.onset_stderr_s};
    return out;
  }
  if (!c.resolved) {
    // The frozen part is within its noise: the onset on the measured plateau (the paper's
    // construction, as before) is an upper bound. Not the tighter bound at S^2 + 2 s.e.: where the
    // plateau is all noise (a bed started flat) that bound runs to the start of the record and
    // beyond, and Y at the onset with it.
    out.resolved = false;
    out.plateau_signal_m = f.plateau_signal_m;
    out.onset = {f.onset_s, f.onset_stderr_s};
    return out;
  }
  out.plateau_signal_m = std::sqrt(c.power_m2);
  const double var_ln = c.power_stderr_m2 * c.power_stderr_m2 / (4 * c.power_m2 * c.power_m2);
  out.onset = plateau_onset(out.plateau_signal_m,
                            var_ln,
                            std::log(f.a0_m),
                            std::pow(f.a0_stderr_m / f.a0_m, 2),
                            f.ln_a0_n_cov,
                            f.n_per_s,
                            f.n_stderr_per_s * f.n_stderr_per_s);
  return out;
}

}  // namespace fingering::growth::steps
