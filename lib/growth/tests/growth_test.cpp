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

// A mode and its second harmonic: the wall mode m = 3 grows at n, and the harmonic at 2k (m = 6)
// has the amplitude a_3^2 / (100 mm), so it grows at 2n once it leaves the noise. Beside them the
// band m = 2, 4 grows at its own, slower rates. The harmonic's rate is the largest, yet it is
// not an independent mode: k_c is m = 3, and m = 6 is labelled a harmonic of it.
TEST(GrowthAnalysis, SecondHarmonicIsNotKc) {
  const auto t = times(0.04, 150);
  const double L = 0.1, p = 2e-4;
  AmplitudeHistory h;
  h.time_s = t;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  const double n3 = 1.5;
  for (int m = 1; m <= 12; ++m) {
    h.k_per_m.push_back(m / (2 * L));
    std::vector<double> a(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double e3 = p * std::exp(n3 * (t[i] - 2.0));
      double s = 0;
      if (m == 2) s = p * std::exp(1.1 * (t[i] - 2.0));
      if (m == 3) s = e3;
      if (m == 4) s = p * std::exp(1.3 * (t[i] - 2.0));
      if (m == 6) s = e3 * e3 / 0.1;
      const double x = s + p * g(rng), y = p * g(rng);
      a[i] = std::hypot(x, y);
    }
    h.amplitude_m.push_back(a);
  }
  const GrowthAnalysis ga = analyse_growth(h);
  ASSERT_EQ(ga.modes[5].status, ModeStatus::kGrew) << ga.modes[5].note;
  EXPECT_NEAR(ga.modes[5].n_per_s, 2 * n3, 0.15 * n3);  // the harmonic does grow at 2n
  EXPECT_GT(ga.modes[5].n_per_s - 2 * ga.modes[5].n_stderr_per_s,
            ga.modes[2].n_per_s - 2 * ga.modes[2].n_stderr_per_s);  // and would win the ranking
  ASSERT_TRUE(ga.kc_index.has_value());
  EXPECT_EQ(*ga.kc_index, 2u);  // m = 3
  EXPECT_EQ(ga.roles[5].exclusion, KcExclusion::kHarmonic);
  ASSERT_TRUE(ga.roles[5].harmonic_of.has_value());
  EXPECT_EQ(*ga.roles[5].harmonic_of, 2u);
  EXPECT_EQ(ga.roles[5].harmonic_order, 2);
  EXPECT_EQ(ga.mode_label(5), "harmonic of k = 0.015 1/mm (h = 2)");
  EXPECT_FALSE(ga.independent(5));
  EXPECT_TRUE(ga.independent(2));
}

// A late artefact: a high-k mode flat until the last 16 samples before the interface nears the
// region's edge (edge_end_s), then "growing" at 5.5 1/s. It is significant and its rate is the
// largest, but its growth is seen only at the end of the linear regime: not k_c.
TEST(GrowthAnalysis, LateBurstNearTheEdgeIsNotKc) {
  const auto t = times(0.04, 150);
  const double p = 2e-4, edge = 4.0;  // sample 100
  AmplitudeHistory h;
  h.time_s = t;
  const std::vector<double> rates = {1.0, 1.4, 1.2, 0, 0, 0, 0, 0, 0, 0};
  for (std::size_t m = 0; m < rates.size(); ++m) {
    h.k_per_m.push_back(static_cast<double>(m + 1) / 0.2);
    if (rates[m] > 0) {
      h.amplitude_m.push_back(
          series(t, p, p * std::exp(-rates[m] * 1.0), rates[m], 0.05, static_cast<unsigned>(m)));
    } else {
      h.amplitude_m.push_back(series(t, p, 1e-12, 0.1, 0.05, static_cast<unsigned>(m + 50)));
    }
  }
  // Mode 9: flat until sample 84, then e^{5.5 (t - t_84)} (below 0.4 lambda until the edge).
  for (std::size_t i = 84; i < t.size(); ++i) {
    h.amplitude_m[8][i] *= std::exp(5.5 * (t[i] - t[84]));
  }
  const GrowthAnalysis ga = analyse_growth(h, {}, edge, "edge");
  ASSERT_EQ(ga.modes[8].status, ModeStatus::kGrew) << ga.modes[8].note;
  EXPECT_EQ(ga.roles[8].exclusion, KcExclusion::kLate);
  EXPECT_GT(ga.modes[8].n_per_s - 2 * ga.modes[8].n_stderr_per_s,
            ga.modes[1].n_per_s - 2 * ga.modes[1].n_stderr_per_s);
  ASSERT_TRUE(ga.kc_index.has_value());
  EXPECT_EQ(*ga.kc_index, 1u);
  EXPECT_EQ(ga.mode_label(8), "late (growth only at the end of the linear regime)");
}

// The onset with the measurement noise taken out: modes whose own plateau p is constant, plus
// detection noise of the same power N2 in every mode (white in x); the measured plateau power
// is p^2 + N2. With N2 estimated from the modes above the band, the onset is where p meets the
// exponential (the truth), not where sqrt(p^2 + N2) does (later by ln(1 + N2/p^2) / 2n).
TEST(GrowthAnalysis, OnsetIsTakenAboveTheMeasurementNoise) {
  const auto t = times(0.04, 150);
  const double p = 1.5e-4, sd = 1.5e-4 / std::sqrt(2.0), n = 1.7, ton = 3.0;
  AmplitudeHistory h;
  h.time_s = t;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, sd);
  double sum = 0, sum_raw = 0;
  int count = 0;
  for (int rep = 0; rep < 20; ++rep) {
    h.k_per_m.clear();
    h.amplitude_m.clear();
    for (int m = 1; m <= 16; ++m) {
      h.k_per_m.push_back(m / 0.2);
      std::vector<double> a(t.size());
      for (std::size_t i = 0; i < t.size(); ++i) {
        const double s = m == 3 ? std::sqrt(p * p + std::pow(p * std::exp(n * (t[i] - ton)), 2))
                                : (m == 2 ? p : 0.0);
        a[i] = std::hypot(s + g(rng), g(rng));
      }
      h.amplitude_m.push_back(a);
    }
    KcRules rules;
    rules.onset_above_noise_floor = true;
    const GrowthAnalysis ga = analyse_growth(h, {}, std::nullopt, "", rules);
    ASSERT_TRUE(ga.noise_floor.known) << ga.noise_floor.note;
    EXPECT_NEAR(ga.noise_floor.power_m2, 2 * sd * sd, 0.3 * 2 * sd * sd);
    const ModeFit& f = ga.modes[2];
    ASSERT_EQ(f.status, ModeStatus::kGrew);
    sum += f.onset_s;
    // Without the noise floor: the onset at the measured plateau (fit_mode alone).
    sum_raw += fit_mode(t, h.amplitude_m[2], h.k_per_m[2]).onset_s;
    ++count;
  }
  // N2 = p^2: at sqrt(P2) the onset would be ln(1 + 1) / 2n = 0.20 s late; the mean A is a little
  // below the rms.
  EXPECT_GT(sum_raw / count - ton, 0.1);
  EXPECT_NEAR(sum / count, ton, 0.06);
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
