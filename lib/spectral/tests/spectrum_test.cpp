#include "fingering/spectral/spectrum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <thread>

#include "fingering/core/error.hpp"
#include "fingering/testing/input_error.hpp"

namespace fingering::spectral {
namespace {

constexpr double kPi = std::numbers::pi;

// Column centres of an even grid over [0, L], keeping columns [skip, n - skip).
std::vector<double> centres(int n, double L, int skip = 0) {
  std::vector<double> x;
  for (int i = skip; i < n - skip; ++i) x.push_back((i + 0.5) * L / n);
  return x;
}

struct Mode {
  double m;  // box mode number (may be fractional)
  double a;  // cosine amplitude
  double phase;
};

std::vector<double> profile(const std::vector<double>& x,
                            double L,
                            const std::vector<Mode>& modes,
                            double mean = 0.1) {
  std::vector<double> z(x.size(), mean);
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (const auto& md : modes) z[i] += md.a * std::cos(2 * kPi * md.m * x[i] / L + md.phase);
  }
  return z;
}

TEST(Spectrum, FullBoxEqualsDirectEq7) {
  const double L = 0.2;
  const int n = 256;
  const auto x = centres(n, L);
  const auto z = profile(x, L, {{3, 0.004, 0.3}, {5, 0.001, -1.0}});
  SpectrumAnalyzer an(x, L, {.basis = Basis::kBoxModes});
  const auto s = an.analyse(z);
  ASSERT_GE(s.amplitude_m.size(), 6u);
  EXPECT_NEAR(s.k_per_m[2], 3 / L, 1e-9);
  EXPECT_NEAR(s.amplitude_m[2], 0.004, 1e-12);
  EXPECT_NEAR(s.amplitude_m[4], 0.001, 1e-12);
  EXPECT_NEAR(s.amplitude_m[0], 0.0, 1e-12);
  EXPECT_NEAR(s.mean_m, 0.1, 1e-12);
  // Independent evaluation of Eq. (7) for every reported mode (mean removed).
  for (std::size_t m = 1; m <= s.raw_abs_m.size(); ++m) {
    std::complex<double> Z = 0;
    for (int i = 0; i < n; ++i) {
      Z += (z[static_cast<std::size_t>(i)] - 0.1) *
           std::polar(1.0, -2 * kPi * static_cast<double>(i) * static_cast<double>(m) / n);
    }
    EXPECT_NEAR(s.raw_abs_m[m - 1], std::abs(Z), 1e-10) << "m=" << m;
  }
}

TEST(Spectrum, BoxModesOnCroppedSamplesAvoidLeakage) {
  // 1000 px across the box, 10 px excluded at each wall: the window is no longer periodic.
  const double L = 0.2;
  const auto x = centres(1000, L, 10);
  const auto z = profile(x, L, {{3, 0.01, 0.7}, {7, 0.0005, 2.0}});
  SpectrumAnalyzer box(x, L, {.basis = Basis::kBoxModes});
  const auto s = box.analyse(z);
  EXPECT_NEAR(s.amplitude_m[2], 0.01, 1e-10);
  EXPECT_NEAR(s.amplitude_m[6], 0.0005, 1e-10);
  for (std::size_t m = 0; m < s.amplitude_m.size(); ++m) {
    if (m != 2 && m != 6) {
      EXPECT_LT(s.amplitude_m[m], 1e-10) << "mode " << m + 1;
    }
  }
  // The plain DFT of the cropped window leaks the dominant mode into its neighbours: this is the
  // trap the box basis avoids (paper-notes).
  SpectrumAnalyzer fft(x, L, {.basis = Basis::kWindowFft});
  const auto f = fft.analyse(z);
  EXPECT_GT(f.amplitude_m[1], 1e-4);
  EXPECT_GT(f.amplitude_m[3], 1e-4);
  EXPECT_NE(box.description(), fft.description());
}

TEST(Spectrum, HannWindowRecoversBinCentredAmplitude) {
  const double L = 0.2;
  const auto x = centres(512, L);
  const auto z = profile(x, L, {{8, 0.002, 0.0}});
  SpectrumAnalyzer an(x, L, {.basis = Basis::kWindowFft, .window = Window::kHann});
  const auto s = an.analyse(z);
  EXPECT_NEAR(s.amplitude_m[7], 0.002, 0.002 * 0.01);
  EXPECT_LT(s.amplitude_m[20], 1e-6);
}

TEST(Spectrum, WallModesRecoverOddCosineModesThatTheBoxBasisSmears) {
  // A bed between side walls: z = 0.1 + 4 mm cos(5 pi x / L) + 1 mm cos(2 pi x / L), sampled on
  // a cropped window (10 of 400 columns cut at each wall). Wall mode 5 (k = 5 / (2L)) has no
  // period that fits the box: the box basis spreads it over many modes, the wall basis does not.
  const double L = 0.2;
  const auto x = centres(400, L, 10);
  std::vector<double> z(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    z[i] = 0.1 + 0.004 * std::cos(5 * kPi * x[i] / L) + 0.001 * std::cos(2 * kPi * x[i] / L);
  }
  SpectrumAnalyzer wall(x, L, {.basis = Basis::kWallModes});
  const auto w = wall.analyse(z);
  ASSERT_GE(w.amplitude_m.size(), 8u);
  EXPECT_NEAR(w.k_per_m[4], 5 / (2 * L), 1e-9);
  EXPECT_NEAR(w.amplitude_m[4], 0.004, 1e-12);
  EXPECT_NEAR(w.amplitude_m[1], 0.001, 1e-12);
  EXPECT_NEAR(w.mean_m, 0.1, 1e-12);
  for (std::size_t m = 0; m < w.amplitude_m.size(); ++m) {
    if (m != 4 && m != 1) {
      EXPECT_LT(w.amplitude_m[m], 1e-12) << m;
    }
  }
  SpectrumAnalyzer box(x, L, {.basis = Basis::kBoxModes});
  const auto b = box.analyse(z);
  std::size_t leaked = 0;
  for (double a : b.amplitude_m) leaked += a > 2e-4;
  EXPECT_GE(leaked, 4u);  // the odd wall mode shows up in many box modes
}

TEST(Spectrum, SameAnswerFromManyThreads) {
  const double L = 0.2;
  const auto x = centres(600, L, 10);
  const auto z = profile(x, L, {{2, 0.003, 0.1}, {4, 0.002, 0.2}});
  SpectrumAnalyzer an(x, L, {.basis = Basis::kBoxModes});
  const auto ref = an.analyse(z);
  std::vector<std::thread> threads;
  std::vector<int> ok(4, 0);
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      bool same = true;
      for (int r = 0; r < 50; ++r) same = same && an.analyse(z).amplitude_m == ref.amplitude_m;
      ok[static_cast<std::size_t>(t)] = same;
    });
  }
  for (auto& th : threads) th.join();
  for (int v : ok) EXPECT_TRUE(v);
}

TEST(Spectrum, RejectsUnusableSamples) {
  EXPECT_INPUT_ERROR(SpectrumAnalyzer(centres(5, 0.2), 0.2),
                     "spectrum: need at least 8 interface samples across the bed, got 5 (the "
                     "analysed region is too narrow: widen it, or leave out fewer columns at the "
                     "walls)");
  auto x = centres(100, 0.2);
  std::swap(x[3], x[4]);
  EXPECT_INPUT_ERROR(SpectrumAnalyzer(x, 0.2),
                     "spectrum: sample positions must increase strictly inside the box");
  EXPECT_INPUT_ERROR(SpectrumAnalyzer(centres(100, 0.2), -1.0),
                     "spectrum: box width must be positive");
  EXPECT_THROW(
      SpectrumAnalyzer(centres(100, 0.2, 5), 0.2, {.basis = Basis::kBoxModes, .max_mode = 60}),
      InputError);
}

}  // namespace
}  // namespace fingering::spectral

namespace fingering::spectral {
namespace {

TEST(Spectrum, AutomaticModeCountKeepsTheLeastSquaresWellConditioned) {
  // 800 px across a 200 mm box, 10 px cut at each wall (the paper's set-up at 4 px/mm). With 100
  // modes the condition number is ~1000: noise in z(x) is amplified into every mode.
  const double L = 0.2;
  const auto x = centres(800, L, 10);
  SpectrumAnalyzer an(x, L, {.basis = Basis::kBoxModes});
  EXPECT_LE(an.condition_number(), 5.0);
  EXPECT_GE(an.max_mode(), 20);  // k up to 0.1 mm^-1, the paper's range
  // Independent white noise of 0.4 mm: every mode's amplitude stays at the noise level expected
  // for N samples (about sigma * sqrt(pi / N)), not amplified.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 4e-4);
  double mean_amp = 0;
  const int trials = 20;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> z(x.size());
    for (auto& v : z) v = g(rng);
    const auto s = an.analyse(z);
    for (double a : s.amplitude_m) mean_amp += a;
  }
  mean_amp /= trials * an.max_mode();
  const double expected = 4e-4 * std::sqrt(kPi / static_cast<double>(x.size()));
  EXPECT_LT(mean_amp, 1.5 * expected);
  EXPECT_GT(mean_amp, 0.7 * expected);
  SpectrumAnalyzer all(x, L, {.basis = Basis::kBoxModes, .max_mode = 100});
  EXPECT_GT(all.condition_number(), 100.0);
}

}  // namespace
}  // namespace fingering::spectral
