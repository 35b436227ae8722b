// Calibration of the growth-rate errors (issue 9, docs/calibration.md): synthetic interfaces
// z(x, t) with known n(k), under white and AR(1) time-correlated fluctuations, through the whole
// analysis (spectrum, plateau, window, GLS fit). Asserts that +-2 s.e. covers the true n in 90-98 %
// of the mode fits for the wall and the box basis, and that the mean relative rate error is below
// 0.2 % for white noise (0.2 % + 2 standard errors of the mean under AR(1) noise, which 40
// interfaces cannot resolve to 0.2 %). Prints the calibration table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "fingering/growth/interface_analysis.hpp"

namespace fingering::growth {
namespace {

constexpr double kPi = std::numbers::pi;

struct Truth {
  int m;
  double n;
};

struct NoiseModel {
  const char* name;
  double tau_s;  // 0: white in time
};

struct Case {
  InterfaceHistory history;
  std::vector<Truth> growing;
};

// One interface: a 0.2 m bed sampled at 200 column centres, 5 cut at each wall; 150 frames at
// 25 fps. Three growing modes m in 2..9 (rates 1.2-2.0 1/s, onsets 1.5-2.5 s), fluctuations
// in modes 1..20 with 0.3 mm rms in all (each coefficient AR(1) with correlation time tau, or
// white), plus 0.25 mm white per-column noise (about a pixel at 4 px/mm).
// wall: modes cos(m pi x / L), sign random; box (periodic x): cos(2 pi m x / L + phase).
Case make_case(bool wall, const NoiseModel& noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double L = 0.2, fps = 25.0, dt = 1.0 / fps;
  const std::size_t T = 150, cols = 200, cut = 5;
  const int fluct_modes = 20;
  const double fluct_rms = 3e-4, column_noise = 2.5e-4;
  // Per-coefficient rms: the fluctuation's variance is split over the modes (a cosine of
  // amplitude c has variance c^2 / 2; box modes have two coefficients).
  const int per_mode = wall ? 1 : 2;
  const double coef_sd = fluct_rms * std::sqrt(2.0 / (fluct_modes * per_mode));

  Case c;
  InterfaceHistory& h = c.history;
  h.box_width_m = L;
  h.periodic_x = !wall;
  for (std::size_t i = cut; i < cols - cut; ++i) {
    h.x_m.push_back((static_cast<double>(i) + 0.5) * L / static_cast<double>(cols));
  }
  std::vector<int> pool = {2, 3, 4, 5, 6, 7, 8, 9};
  std::shuffle(pool.begin(), pool.end(), rng);
  struct Growing {
    int m;
    double n, a0, phase;
  };
  std::vector<Growing> g;
  for (int k = 0; k < 3; ++k) {
    Growing gm{pool[static_cast<std::size_t>(k)], 1.2 + 0.8 * uni(rng), 0, 0};
    const double onset = 1.5 + uni(rng);
    gm.a0 = 2.0 * coef_sd * std::exp(-gm.n * onset) * (uni(rng) < 0.5 ? -1.0 : 1.0);
    gm.phase = 2 * kPi * uni(rng);
    g.push_back(gm);
    c.growing.push_back({gm.m, gm.n});
  }
  // Basis functions at the samples, once (cosines are most of the cost otherwise).
  std::vector<std::vector<double>> shape, fluct;
  for (const auto& gm : g) {
    std::vector<double> v;
    for (double x : h.x_m) {
      v.push_back(wall ? std::cos(kPi * gm.m * x / L)
                       : std::cos(2 * kPi * gm.m * x / L + gm.phase));
    }
    shape.push_back(v);
  }
  for (int j = 1; j <= fluct_modes; ++j) {
    for (int part = 0; part < per_mode; ++part) {
      std::vector<double> v;
      for (double x : h.x_m) {
        v.push_back(wall        ? std::cos(kPi * j * x / L)
                    : part == 0 ? std::cos(2 * kPi * j * x / L)
                                : std::sin(2 * kPi * j * x / L));
      }
      fluct.push_back(v);
    }
  }
  const double rho = noise.tau_s > 0 ? std::exp(-dt / noise.tau_s) : 0.0;
  const double innov = std::sqrt(1.0 - rho * rho);
  std::vector<double> xi(static_cast<std::size_t>(fluct_modes * per_mode));
  for (auto& v : xi) v = coef_sd * gauss(rng);  // stationary start
  for (std::size_t t = 0; t < T; ++t) {
    const double time = dt * static_cast<double>(t);
    h.time_s.push_back(time);
    if (t > 0) {
      for (auto& v : xi) v = rho * v + innov * coef_sd * gauss(rng);
    }
    for (std::size_t i = 0; i < h.x_m.size(); ++i) {
      double z = 0.06;
      for (std::size_t k = 0; k < g.size(); ++k) {
        const double s = g[k].a0 * std::exp(g[k].n * time);
        z += s * shape[k][i];
      }
      for (std::size_t j = 0; j < xi.size(); ++j) z += xi[j] * fluct[j][i];
      h.z_m.push_back(z + column_noise * gauss(rng));
    }
  }
  return c;
}

struct Tally {
  std::size_t fits = 0, covered = 0, missed_growth = 0, false_growth = 0, growing = 0;
  double sum_rel = 0, sum_rel2 = 0, sum_z2 = 0, sum_rho = 0, sum_w = 0;
};

Tally run(bool wall, const NoiseModel& noise, std::size_t interfaces) {
  Tally tally;
  AnalysisOptions o;
  o.spectrum.max_mode = wall ? 24 : 12;  // k up to 0.06 1/mm either way
  for (std::size_t s = 0; s < interfaces; ++s) {
    const Case c = make_case(wall, noise, 1000 + 7919 * s + (wall ? 0 : 500000));
    const InterfaceAnalysis a = analyse_interfaces(c.history, o);
    for (std::size_t i = 0; i < a.growth.modes.size(); ++i) {
      const ModeFit& f = a.growth.modes[i];
      // Mode number of this k on the basis' own scale.
      const double m_real = f.k_per_m * (wall ? 2 * c.history.box_width_m : c.history.box_width_m);
      const int m = static_cast<int>(std::lround(m_real));
      const Truth* truth = nullptr;
      for (const auto& t : c.growing) {
        if (t.m == m) truth = &t;
      }
      if (truth) ++tally.growing;
      if (f.status != ModeStatus::kGrew) {
        if (truth) ++tally.missed_growth;
        continue;
      }
      if (!truth) {
        ++tally.false_growth;
        continue;
      }
      ++tally.fits;
      const double z = (f.n_per_s - truth->n) / f.n_stderr_per_s;
      if (std::abs(z) <= 2.0) ++tally.covered;
      const double rel = (f.n_per_s - truth->n) / truth->n;
      tally.sum_rel += rel;
      tally.sum_rel2 += rel * rel;
      tally.sum_z2 += z * z;
      tally.sum_rho += f.noise_correlation;
      tally.sum_w += f.noise_correlated_fraction;
    }
  }
  return tally;
}

// Coverage: the target (90-98 %) is asserted on every row. Bias: the target
// (|bias| < 0.2 %) is asserted for white noise. Under AR(1) noise the mean error of 40
// interfaces has a standard error of 0.23-0.42 %, larger than the target itself, so those rows
// assert |bias| < 0.2 % + 2 s.e.: a sample consistent with the target. Measured on 720
// interfaces per row (docs/calibration.md) the bias is within +-0.1 % on every row with the
// second-order correction (Eq. G6), +0.1 to +0.3 % without it; the correction itself is
// resolved by FitMode.SecondOrderBiasOfTheRateIsRemoved (growth_test.cpp).
TEST(Calibration, TwoStandardErrorsCoverTheTruthAndRatesAreUnbiased) {
  struct Row {
    bool wall;
    NoiseModel noise;
    bool bias_within_stderr;  // |bias| < 0.2 % + 2 s.e. instead of < 0.2 %
  };
  const Row rows[] = {{true, {"white", 0.0}, false},
                      {true, {"AR(1) tau 0.4 s", 0.4}, true},
                      {true, {"AR(1) tau 1 s", 1.0}, true},
                      {false, {"white", 0.0}, false},
                      {false, {"AR(1) tau 0.4 s", 0.4}, true},
                      {false, {"AR(1) tau 1 s", 1.0}, true}};
  constexpr std::size_t kInterfaces = 40;  // per row: 240 interfaces, ~700 mode fits in all
  std::printf(
      "| basis | noise | interfaces | mode fits | coverage of +-2 s.e. | bias (+- s.e.) | "
      "rms error | rms z | mean rho | mean w | missed | false |\n");
  for (const Row& r : rows) {
    const Tally t = run(r.wall, r.noise, kInterfaces);
    const std::string what = std::string(r.wall ? "wall " : "box ") + r.noise.name;
    ASSERT_GE(t.fits, 100u) << what;
    const double fits = static_cast<double>(t.fits);
    const double coverage = static_cast<double>(t.covered) / fits;
    const double bias = t.sum_rel / fits;
    const double rms = std::sqrt(t.sum_rel2 / fits);
    const double bias_stderr = std::sqrt(std::max(0.0, t.sum_rel2 / fits - bias * bias) / fits);
    std::printf(
        "| %s | %s | %zu | %zu | %.1f %% | %+.2f %% (+- %.2f) | %.2f %% | %.2f | %.2f | %.2f | %zu "
        "of %zu | %zu |\n",
        r.wall ? "wall" : "box",
        r.noise.name,
        kInterfaces,
        t.fits,
        100 * coverage,
        100 * bias,
        100 * bias_stderr,
        100 * rms,
        std::sqrt(t.sum_z2 / fits),
        t.sum_rho / fits,
        t.sum_w / fits,
        t.missed_growth,
        t.growing,
        t.false_growth);
    EXPECT_GE(coverage, 0.90) << what;
    EXPECT_LE(coverage, 0.98) << what;
    EXPECT_LT(std::abs(bias), 0.002 + (r.bias_within_stderr ? 2 * bias_stderr : 0.0)) << what;
    // Fluctuation-only modes are (almost) never taken for growth, growing ones rarely missed.
    EXPECT_LE(t.false_growth, kInterfaces / 10) << what;
    EXPECT_LE(t.missed_growth, t.growing / 20) << what;
  }
}

}  // namespace
}  // namespace fingering::growth
