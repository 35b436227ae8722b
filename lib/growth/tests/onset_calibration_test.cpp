// The onset on the coherent plateau (mode_fit_steps.hpp, coherent_plateau; docs/calibration.md
// "The onset and k_c"): the estimator against constructed series with a known frozen part, the
// analysis of a history with components against its truth, and a small version of the
// calibration tool (bench/calibration/onset_kc.cpp) on the interfaces of onset_cases.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "fingering/growth/interface_analysis.hpp"
#include "fingering/growth/mode_fit_steps.hpp"
#include "onset_cases.hpp"

namespace fingering::growth {
namespace {

// A frozen perturbation S = (3, -4) (|S| = 5) under complex noise of 4 per component, white and
// AR(1) (rho 0.8, w 1): the coherent power is unbiased (mean over 4000 series within 3 of its
// standard errors of 25) and its quoted s.e. is the spread's; the incoherent power is 2 x 16.
TEST(CoherentPlateau, IsUnbiasedAndItsErrorIsTheSpread) {
  for (double rho : {0.0, 0.8}) {
    std::mt19937_64 rng(rho > 0 ? 7 : 8);
    std::normal_distribution<double> g(0.0, 1.0);
    const std::size_t b = 60, reps = 4000;
    double sum = 0, sum2 = 0, sum_se2 = 0, sum_noise = 0;
    for (std::size_t r = 0; r < reps; ++r) {
      std::vector<double> c(b), s(b);
      double e1 = 4 * g(rng), e2 = 4 * g(rng);
      for (std::size_t i = 0; i < b; ++i) {
        if (i > 0) {
          e1 = rho * e1 + std::sqrt(1 - rho * rho) * 4 * g(rng);
          e2 = rho * e2 + std::sqrt(1 - rho * rho) * 4 * g(rng);
        }
        c[i] = 3 + e1;
        s[i] = -4 + e2;
      }
      const auto cp = steps::coherent_plateau(c, s, b, {rho, 1.0});
      sum += cp.power_m2;
      sum2 += cp.power_m2 * cp.power_m2;
      sum_se2 += cp.power_stderr_m2 * cp.power_stderr_m2;
      sum_noise += cp.noise_power_m2;
    }
    const double mean = sum / reps, sd = std::sqrt(sum2 / reps - mean * mean);
    EXPECT_NEAR(mean, 25.0, 3 * sd / std::sqrt(reps)) << rho;
    EXPECT_NEAR(std::sqrt(sum_se2 / reps) / sd, 1.0, 0.1) << rho;
    EXPECT_NEAR(sum_noise / reps, 32.0, 1.0) << rho;
  }
  // A wall mode: one component, the sine absent; white (g = 1).
  const std::vector<double> c = {1.0, 1.2, 0.8, 1.1, 0.9, 1.0, 1.2, 0.8, 1.1, 0.9};
  const auto one = steps::coherent_plateau(c, {}, c.size(), {});
  const double v = 0.2 / 9 / 10;  // sample variance 0.2 / 9 over 10 samples
  EXPECT_NEAR(one.power_m2, 1.0 - v, 1e-12);
  EXPECT_NEAR(one.noise_power_m2, 0.2 / 9, 1e-12);
  EXPECT_NEAR(one.effective_samples, 10.0, 1e-12);
  EXPECT_TRUE(one.resolved);
  // The same samples as 6 of them: fewer than 8 effective samples, an upper bound only.
  const auto six = steps::coherent_plateau(c, {}, 6, {});
  EXPECT_FALSE(six.resolved);
  EXPECT_GT(six.upper_power_m2, six.power_m2);
  // The growth's rise in the plateau's last samples: a(t) = sqrt(S^2 + f_i) exactly, S = 2,
  // recovered (no noise: the model's mean amplitude meets R at S).
  std::vector<double> rise(40), x(40);
  for (std::size_t i = 0; i < x.size(); ++i) {
    rise[i] = std::pow(0.5 * std::exp(0.1 * static_cast<double>(i)), 2);
    x[i] = std::sqrt(4.0 + rise[i]) + (i % 2 ? 1e-9 : -1e-9);
  }
  const auto risen = steps::coherent_plateau(x, {}, x.size(), {}, rise);
  EXPECT_NEAR(risen.power_m2, 4.0, 1e-6);
  EXPECT_GT(steps::coherent_plateau(x, {}, x.size(), {}).power_m2, 4.5);  // the rise ignored
}

// The calibration's cases, 4 interfaces per basis with white noise: every grown mode of the
// truth has its onset within 2 s.e. of the truth in >= 85 % (the measured plateau puts it
// 0.1-0.5 s late), or, where the plateau is not resolved, below the upper bound + 2 s.e.;
// k_c is the truth's peak, the nonlinear harmonic is labelled as such, nothing else grows.
TEST(OnsetCalibration, SmallSampleRecoversTheTruth) {
  namespace oc = onset_cases;
  std::size_t fits = 0, covered = 0;
  double late_measured = 0;
  for (bool wall : {true, false}) {
    AnalysisOptions o;
    o.spectrum.max_mode = wall ? 40 : 20;
    AnalysisOptions measured = o;
    measured.kc.onset_coherent_plateau = false;
    for (std::uint64_t s = 0; s < 4; ++s) {
      const oc::Case c = oc::make_case(wall, 0.0, 3000000 + 7919 * s + (wall ? 0 : 300009));
      const InterfaceAnalysis a = analyse_interfaces(c.history, o);
      const InterfaceAnalysis b = analyse_interfaces(c.history, measured);
      ASSERT_NE(a.growth.kc(), nullptr) << wall << s;
      EXPECT_EQ(oc::kc_verdict(c, true, a.growth.kc()->k_per_m), oc::KcVerdict::kPeak) << wall << s;
      for (std::size_t i = 0; i < a.growth.modes.size(); ++i) {
        const ModeFit& f = a.growth.modes[i];
        // The rates do not depend on where the onset is taken.
        EXPECT_EQ(f.n_per_s, b.growth.modes[i].n_per_s);
        EXPECT_EQ(f.n_stderr_per_s, b.growth.modes[i].n_stderr_per_s);
        if (f.status != ModeStatus::kGrew) continue;
        const oc::TrueMode* t = oc::truth_of(c, f.k_per_m);
        if (!t) {
          EXPECT_EQ(oc::mode_number(c, f.k_per_m), 2 * c.m_c) << wall << s << " k " << f.k_per_m;
          EXPECT_EQ(a.growth.roles[i].exclusion, KcExclusion::kHarmonic) << wall << s;
          continue;
        }
        if (!f.onset_note.empty()) {  // an upper bound: the truth is below it
          EXPECT_LE(t->onset_s, f.onset_s + 2 * f.onset_stderr_s) << wall << s;
          continue;
        }
        ++fits;
        if (std::abs(f.onset_s - t->onset_s) <= 2 * f.onset_stderr_s) ++covered;
        late_measured += b.growth.modes[i].onset_s - t->onset_s;
      }
    }
  }
  ASSERT_GE(fits, 16u);
  EXPECT_GE(static_cast<double>(covered) / static_cast<double>(fits), 0.85);
  EXPECT_GT(late_measured / static_cast<double>(fits), 0.1);
}

// A detection error frozen in time (Eq. G8): the same coefficient in every frame, in every mode,
// of the size of the plateaus. No statistic of a mode's own series separates it from the frozen
// perturbation; the modes that did not grow carry it alone, so their coherent power is its level.
// Without that floor the coherent plateau holds both and the onsets come late; with it they are
// covered by +- 2 s.e. (the mode's own draw of the frozen error counted in the s.e.).
TEST(OnsetCalibration, FrozenDetectionErrorIsTakenOutOfThePlateau) {
  namespace oc = onset_cases;
  std::size_t fits = 0, covered = 0, covered_without = 0, bounds = 0;
  double late_without = 0, late_with = 0, floor_ratio = 0;
  std::size_t floors = 0;
  for (bool wall : {true, false}) {
    AnalysisOptions o;
    o.spectrum.max_mode = wall ? 40 : 20;
    AnalysisOptions without = o;
    without.kc.onset_frozen_floor = false;
    for (std::uint64_t s = 0; s < 6; ++s) {
      const oc::Case c = oc::make_case(wall, 0.0, 5000000 + 7919 * s + (wall ? 0 : 300009), 0.3);
      const InterfaceAnalysis a = analyse_interfaces(c.history, o);
      const InterfaceAnalysis b = analyse_interfaces(c.history, without);
      ASSERT_NE(a.growth.kc(), nullptr) << wall << s;
      for (std::size_t i = 0; i < a.growth.modes.size(); ++i) {
        const ModeFit& f = a.growth.modes[i];
        EXPECT_EQ(f.n_per_s, b.growth.modes[i].n_per_s);  // the rates do not depend on it
        const oc::TrueMode* t = oc::truth_of(c, f.k_per_m);
        if (f.status != ModeStatus::kGrew || !t) continue;
        // F per mode: (0.3 coef_sd)^2 (wall: one component). Box: modes 21-40 of the frozen
        // error are outside the basis (max_mode 20) and leak into it; not compared.
        if (wall) {
          const double coef_sd = 3e-4 * std::sqrt(2.0 / 20.0);
          floor_ratio += f.frozen_floor_m * f.frozen_floor_m / std::pow(0.3 * coef_sd, 2);
          ++floors;
        }
        if (!f.onset_note.empty()) {  // an upper bound: the truth is below it
          EXPECT_LE(t->onset_s, f.onset_s + 2 * f.onset_stderr_s) << wall << s;
          ++bounds;
          continue;
        }
        const ModeFit& g = b.growth.modes[i];
        ++fits;
        covered += std::abs(f.onset_s - t->onset_s) <= 2 * f.onset_stderr_s ? 1 : 0;
        late_with += f.onset_s - t->onset_s;
        if (g.onset_note.empty()) {
          covered_without += std::abs(g.onset_s - t->onset_s) <= 2 * g.onset_stderr_s ? 1 : 0;
          late_without += g.onset_s - t->onset_s;
        } else {
          late_without += g.onset_s - t->onset_s;  // the measured plateau's onset
        }
      }
    }
  }
  std::printf(
      "frozen floor: %zu fits, covered %zu (without the floor %zu), mean late %.3f s "
      "(without %.3f s), %zu bounds, F / truth (wall) %.2f\n",
      fits,
      covered,
      covered_without,
      late_with / static_cast<double>(fits),
      late_without / static_cast<double>(fits),
      bounds,
      floor_ratio / static_cast<double>(floors));
  ASSERT_GE(fits, 10u);
  EXPECT_GE(static_cast<double>(covered) / static_cast<double>(fits), 0.85);
  // The floor's level (wall basis): the mean of max(0, F) over the grown modes against the
  // truth; each case's F is a mean over 6 modes of one draw each (relative sd 0.6).
  EXPECT_NEAR(floor_ratio / static_cast<double>(floors), 1.0, 0.5);
}

}  // namespace
}  // namespace fingering::growth
