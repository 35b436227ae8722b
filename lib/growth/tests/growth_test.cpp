#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fingering/core/error.hpp"
#include "fingering/growth/growth_analysis.hpp"
#include "fingering/testing/input_error.hpp"

namespace fingering::growth {
namespace {

// Ground truth: a mode with a noise plateau p that grows as A0 e^{n t}; the two meet at
// t_on = ln(p / A0) / n. The amplitude is sqrt(p^2 + (A0 e^{nt})^2), optionally with
// multiplicative noise.
std::vector<double> series(const std::vector<double>& t,
                           double p,
                           double a0,
                           double n,
                           double noise = 0.0,
                           unsigned seed = 1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, noise);
  std::vector<double> a(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double e = a0 * std::exp(n * t[i]);
    a[i] = std::sqrt(p * p + e * e) * (noise > 0 ? std::exp(g(rng)) : 1.0);
  }
  return a;
}

std::vector<double> times(double dt, std::size_t count) {
  std::vector<double> t(count);
  for (std::size_t i = 0; i < count; ++i) t[i] = dt * static_cast<double>(i);
  return t;
}

TEST(FitMode, RecoversRateAndOnsetOfACleanMode) {
  const auto t = times(0.04, 200);  // 25 fps, 8 s
  const double k = 15.0;            // 0.015 mm^-1 in 1/m
  const double p = 2e-4, n = 1.67, ton = 3.0;
  const double a0 = p * std::exp(-n * ton);
  const auto a = series(t, p, a0, n);
  const ModeFit f = fit_mode(t, a, k);
  ASSERT_EQ(f.status, ModeStatus::kGrew) << f.note;
  EXPECT_NEAR(f.n_per_s, n, 0.02 * n);
  EXPECT_NEAR(f.onset_s, ton, 0.15);
  EXPECT_NEAR(f.plateau_m, p, 0.1 * p);
  EXPECT_TRUE(f.reached_nonlinear);
  // The window ends below 0.4 lambda and starts after the plateau.
  EXPECT_LT(a0 * std::exp(n * f.window_end_s), 0.4 / k);
  EXPECT_GT(f.window_start_s, ton);
  EXPECT_GE(f.window_points, 5u);
}

TEST(FitMode, NoisyModeGivesRateWithinErrorBars) {
  const auto t = times(0.04, 200);
  const double p = 2e-4, n = 1.2, ton = 2.5;
  const auto a = series(t, p, p * std::exp(-n * ton), n, 0.05, 7);
  const ModeFit f = fit_mode(t, a, 15.0);
  ASSERT_EQ(f.status, ModeStatus::kGrew);
  EXPECT_NEAR(f.n_per_s, n, 0.04 * n);
  EXPECT_GT(f.n_stderr_per_s, 0.0);
  EXPECT_LT(std::abs(f.n_per_s - n), 4 * f.n_stderr_per_s + 0.01);
  EXPECT_NEAR(f.onset_s, ton, 0.3);
  EXPECT_NEAR(f.rms_log_residual, 0.05, 0.03);
}

TEST(FitMode, FlatNoiseIsNoGrowth) {
  const auto t = times(0.04, 150);
  const auto a = series(t, 3e-4, 1e-12, 0.1, 0.2, 3);
  const ModeFit f = fit_mode(t, a, 15.0);
  EXPECT_EQ(f.status, ModeStatus::kNoGrowth);
  EXPECT_FALSE(f.note.empty());
}

TEST(FitMode, TooFewPointsBelowTheNonlinearLimit) {
  // Sampled so coarsely that the mode jumps from plateau to beyond 0.4 lambda in two frames.
  const auto t = times(1.0, 8);
  const auto a = series(t, 1e-4, 1e-4 * std::exp(-3 * 5.0), 3.0);
  const ModeFit f = fit_mode(t, a, 15.0);
  EXPECT_EQ(f.status, ModeStatus::kTooFewPoints);
}

TEST(FitMode, WindowOverrideIsHonoured) {
  const auto t = times(0.04, 200);
  const double p = 2e-4, n = 1.67;
  const auto a = series(t, p, p * std::exp(-n * 3.0), n);
  FitOptions o;
  o.window_start_s = 4.0;
  o.window_end_s = 5.0;
  const ModeFit f = fit_mode(t, a, 15.0, o);
  ASSERT_EQ(f.status, ModeStatus::kGrew);
  EXPECT_NEAR(f.window_start_s, 4.0, 0.041);
  EXPECT_NEAR(f.window_end_s, 5.0, 0.041);
  EXPECT_NEAR(f.n_per_s, n, 0.01 * n);
}

TEST(FitMode, SecondOrderBiasOfTheRateIsRemoved) {
  // Eq. G6 (docs/theory.md): a mode whose window ends at a low signal-to-noise ratio (another
  // mode ended the linear regime at 3 s, S/noise ~ 19 there) under AR(1) noise (tau = 1 s) plus
  // white noise. Its least-squares rate is biased high by about var(n) / n; 800 realisations
  // resolve that, and the corrected rate must be unbiased within its standard error.
  const auto t = times(0.04, 100);
  const double sd = 1e-4, white = 3e-5, n = 1.5, onset = 1.5, rho = 0.96;
  const double a0 = 2 * sd * std::exp(-n * onset);
  const NoiseCorrelation noise{rho, sd * sd / (sd * sd + white * white)};
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  double sum = 0, sum2 = 0, usum = 0, usum2 = 0;
  int grew = 0;
  for (int r = 0; r < 800; ++r) {
    std::vector<double> a(t.size());
    double x = sd * g(rng);
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (i > 0) x = rho * x + std::sqrt(1 - rho * rho) * sd * g(rng);
      a[i] = std::abs(a0 * std::exp(n * t[i]) + x + white * g(rng));
    }
    const ModeFit f = fit_mode(t, a, 5.0, {}, 3.0, noise);
    if (f.status != ModeStatus::kGrew) continue;
    ++grew;
    const double e = (f.n_per_s - n) / n;
    const double u = (f.n_per_s + f.n_bias_correction_per_s - n) / n;  // before the correction
    sum += e;
    sum2 += e * e;
    usum += u;
    usum2 += u * u;
  }
  ASSERT_GE(grew, 700);
  const double m = sum / grew, um = usum / grew;
  const double se = std::sqrt((sum2 / grew - m * m) / grew);
  const double use = std::sqrt((usum2 / grew - um * um) / grew);
  EXPECT_GT(um, 2 * use) << "uncorrected " << um << " +- " << use;  // the bias is there
  EXPECT_GT(um - m, 0.01);  // and the correction is material
  EXPECT_LT(std::abs(m), 2 * se) << "corrected " << m << " +- " << se;
}

TEST(GrowthAnalysis, PicksFastestModeAsKcAndChecksDominance) {
  const auto t = times(0.04, 200);
  AmplitudeHistory h;
  h.time_s = t;
  const std::vector<double> rates = {0.8, 1.3, 1.67, 1.4, 0.0};  // modes 1..5 of a 0.2 m box
  for (std::size_t m = 0; m < rates.size(); ++m) {
    const double k = static_cast<double>(m + 1) / 0.2;
    h.k_per_m.push_back(k);
    const double p = 2e-4;
    h.amplitude_m.push_back(rates[m] > 0 ? series(t,
                                                  p,
                                                  p * std::exp(-rates[m] * 3.0),
                                                  rates[m],
                                                  0.02,
                                                  static_cast<unsigned>(m + 10))
                                         : series(t, p, 1e-12, 0.1, 0.05, 99));
  }
  const GrowthAnalysis g = analyse_growth(h);
  ASSERT_TRUE(g.kc_index.has_value());
  EXPECT_EQ(*g.kc_index, 2u);
  EXPECT_NEAR(g.kc()->n_per_s, 1.67, 0.05);
  EXPECT_EQ(g.modes[4].status, ModeStatus::kNoGrowth);
  EXPECT_TRUE(g.dominant_constant);
  EXPECT_DOUBLE_EQ(g.dominant_is_kc_fraction, 1.0);
  for (std::size_t m = 0; m < 4; ++m) {
    ASSERT_EQ(g.modes[m].status, ModeStatus::kGrew) << m;
    EXPECT_NEAR(g.modes[m].n_per_s, rates[m], 0.05 * rates[m]) << m;
  }
}

TEST(GrowthAnalysis, RejectsMalformedHistory) {
  AmplitudeHistory h;
  h.time_s = {0.0, 1.0, 0.5};
  h.k_per_m = {1.0};
  h.amplitude_m = {{1, 2, 3}};
  EXPECT_INPUT_ERROR(analyse_growth(h),
                     "growth analysis: times must increase strictly (sample 2 at 0.5 s)");
  h.time_s = {0.0, 1.0, 2.0};
  h.amplitude_m = {{1, 2}};
  EXPECT_INPUT_ERROR(analyse_growth(h), "growth analysis: mode 1 has 2 samples, expected 3");
  h.amplitude_m = {{1, std::nan(""), 2}};
  EXPECT_INPUT_ERROR(analyse_growth(h),
                     "growth analysis: mode 1 has a negative or non-finite amplitude");
}

}  // namespace
}  // namespace fingering::growth
