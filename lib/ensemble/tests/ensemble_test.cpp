// The ensemble statistics on constructed replicates: exact values on hand-made sets, the
// chi^2 p-value against closed forms and tables, and the behaviour over many drawn ensembles
// with a known spread (fit errors alone, or an extra spread between realisations).
#include "fingering/ensemble/ensemble.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace fingering::ensemble {
namespace {

Replicate grew(double k_per_m, double n, double se, double dk = 5.0, double onset = 3.0) {
  Replicate r;
  r.name = "r";
  r.grew = true;
  r.k_c_per_m = k_per_m;
  r.n_per_s = n;
  r.n_stderr_per_s = se;
  r.mode_spacing_per_m = dk;
  r.onset_s = onset;
  r.onset_stderr_s = 0.05;
  return r;
}

TEST(Ensemble, PValueMatchesClosedFormsAndTables) {
  // dof 2: Q(1, x/2) = exp(-x/2) exactly.
  for (double x : {0.1, 1.0, 3.0, 10.0, 40.0}) {
    EXPECT_NEAR(chi2_p_value(x, 2), std::exp(-0.5 * x), 1e-13) << x;
  }
  // dof 1: P(chi2 >= x) = erfc(sqrt(x / 2)).
  for (double x : {0.01, 0.5, 3.841458820694124, 9.0}) {
    EXPECT_NEAR(chi2_p_value(x, 1), std::erfc(std::sqrt(0.5 * x)), 1e-13) << x;
  }
  // Table values (the 5 % and 1 % points).
  EXPECT_NEAR(chi2_p_value(18.307038053275146, 10), 0.05, 1e-12);
  EXPECT_NEAR(chi2_p_value(6.6348966010212145, 1), 0.01, 1e-12);
  EXPECT_NEAR(chi2_p_value(50.892181311517, 30), 0.01, 1e-10);
  EXPECT_DOUBLE_EQ(chi2_p_value(0.0, 4), 1.0);
  EXPECT_TRUE(std::isnan(chi2_p_value(1.0, 0)));
  EXPECT_TRUE(std::isnan(chi2_p_value(-1.0, 3)));
}

TEST(Ensemble, HandMadeSetGivesTheHandComputedNumbers) {
  // n = 3.68 +- 0.33 and 4.84 +- 0.21 (the two seeds), k_c 15 and 15 cycles/m.
  const Ensemble e = combine({grew(15.0, 3.68, 0.33), grew(15.0, 4.84, 0.21)});
  EXPECT_EQ(e.replicates, 2u);
  EXPECT_EQ(e.n.count, 2u);
  EXPECT_NEAR(e.n.mean, 4.26, 1e-12);
  EXPECT_NEAR(e.n.sd, std::abs(4.84 - 3.68) / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(e.n.se, std::abs(4.84 - 3.68) / 2.0, 1e-12);
  const double w1 = 1 / (0.33 * 0.33), w2 = 1 / (0.21 * 0.21);
  const double nw = (w1 * 3.68 + w2 * 4.84) / (w1 + w2);
  EXPECT_NEAR(e.n_weighted_mean_per_s, nw, 1e-12);
  EXPECT_NEAR(e.n_weighted_stderr_per_s, 1 / std::sqrt(w1 + w2), 1e-12);
  // Two values: chi^2 = (a - b)^2 / (sa^2 + sb^2), 1 dof.
  const double chi2 = (4.84 - 3.68) * (4.84 - 3.68) / (0.33 * 0.33 + 0.21 * 0.21);
  EXPECT_NEAR(e.chi2, chi2, 1e-10);
  EXPECT_EQ(e.dof, 1u);
  EXPECT_NEAR(e.p_value, std::erfc(std::sqrt(0.5 * chi2)), 1e-12);
  EXPECT_TRUE(e.spread_exceeds_fit_errors);  // 3 combined s.e.: p = 0.003
  EXPECT_NE(e.note.find("exceeds"), std::string::npos) << e.note;
  ASSERT_EQ(e.k_c_distribution.size(), 1u);
  EXPECT_EQ(e.k_c_distribution[0].count, 2u);
  // Same k_c: no spread in lambda_c, the resolution dk / sqrt(12) lambda^2 remains.
  EXPECT_NEAR(e.lambda_c.mean, 1 / 15.0, 1e-15);
  EXPECT_NEAR(e.lambda_c.sd, 0.0, 1e-15);
  EXPECT_NEAR(e.lambda_c_error_m, 5.0 / (15.0 * 15.0) / std::sqrt(12.0), 1e-15);
}

TEST(Ensemble, KcDistributionAndReplicatesWithoutGrowth) {
  Replicate none;
  none.name = "flat.h5";
  none.note = "no mode grew";
  const Ensemble e = combine({grew(10.0, 2.0, 0.1),
                              grew(15.0, 2.2, 0.1),
                              none,
                              grew(15.0, 2.1, 0.1),
                              grew(10.0 * (1 + 1e-12), 1.9, 0.1)});
  EXPECT_EQ(e.replicates, 5u);
  EXPECT_EQ(e.n.count, 4u);  // never a point at n = 0
  ASSERT_EQ(e.without_growth.size(), 1u);
  EXPECT_EQ(e.without_growth[0], "flat.h5");
  EXPECT_NEAR(e.n.mean, 2.05, 1e-12);
  ASSERT_EQ(e.k_c_distribution.size(), 2u);
  EXPECT_NEAR(e.k_c_distribution[0].k_per_m, 10.0, 1e-9);
  EXPECT_EQ(e.k_c_distribution[0].count, 2u);
  EXPECT_EQ(e.k_c_distribution[1].count, 2u);
  // lambda: 0.1, 1/15, 1/15, 0.1: mean and sample sd by hand.
  const double lm = (0.2 + 2.0 / 15.0) / 4.0;
  EXPECT_NEAR(e.lambda_c.mean, lm, 1e-12);
  const double d = 0.1 - lm;
  const double sd = std::sqrt(4 * d * d / 3.0);
  EXPECT_NEAR(e.lambda_c.sd, sd, 1e-12);
  EXPECT_NEAR(e.lambda_c.se, sd / 2.0, 1e-12);
  EXPECT_NE(e.note.find("no mode grew in 1"), std::string::npos) << e.note;
  // One replicate with growth: no spread, a note, no chi^2.
  const Ensemble one = combine({grew(10.0, 2.0, 0.1), none});
  EXPECT_TRUE(std::isnan(one.n.se));
  EXPECT_TRUE(std::isnan(one.chi2));
  EXPECT_FALSE(one.spread_exceeds_fit_errors);
  EXPECT_NE(one.note.find("fewer than 2"), std::string::npos);
}

// Many drawn ensembles of N replicates: n_i = n_true + tau z_i + sigma e_i, reported s.e. sigma.
struct Drawn {
  double flagged = 0;    // fraction with spread_exceeds_fit_errors
  double covered = 0;    // fraction with |mean - n_true| <= 2 se (spread's s.e.)
  double covered_t = 0;  // fraction with |mean - n_true| <= half_width_95 (t_{N-1} se)
  double p_below_half = 0;
};

Drawn draw(double tau, double sigma, int replicates, int trials, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Drawn d;
  for (int t = 0; t < trials; ++t) {
    std::vector<Replicate> reps;
    for (int i = 0; i < replicates; ++i) {
      reps.push_back(grew(15.0, 4.0 + tau * g(rng) + sigma * g(rng), sigma));
    }
    const Ensemble e = combine(reps);
    d.flagged += e.spread_exceeds_fit_errors ? 1 : 0;
    d.covered += std::abs(e.n.mean - 4.0) <= 2.0 * e.n.se ? 1 : 0;
    d.covered_t += std::abs(e.n.mean - 4.0) <= e.n.half_width_95 ? 1 : 0;
    d.p_below_half += e.p_value < 0.5 ? 1 : 0;
  }
  d.flagged /= trials;
  d.covered /= trials;
  d.covered_t /= trials;
  d.p_below_half /= trials;
  return d;
}

TEST(Ensemble, DrawnEnsemblesFlagExtraSpreadAndCoverTheTruth) {
  // Fit errors explain the spread: chi^2 flags ~alpha of the ensembles, p is uniform.
  const Drawn honest = draw(0.0, 0.2, 10, 4000, 11);
  EXPECT_NEAR(honest.flagged, 0.05, 0.012);
  EXPECT_NEAR(honest.p_below_half, 0.5, 0.03);
  // mean +- 2 s.e. of the spread with 10 replicates: t_9 gives 92.4 % coverage; the Student-t
  // half-width (t_9(0.975) = 2.262 s.e.) gives 95 %.
  EXPECT_NEAR(honest.covered, 0.924, 0.015);
  EXPECT_NEAR(honest.covered_t, 0.95, 0.012);
  // Realisations differ by tau = 0.5 (2.5 sigma): flagged nearly always; the spread's s.e. still
  // covers the truth, where the fit errors alone (0.2 / sqrt(10)) would not.
  const Drawn spread = draw(0.5, 0.2, 10, 4000, 12);
  EXPECT_GT(spread.flagged, 0.95);
  EXPECT_NEAR(spread.covered, 0.924, 0.015);
  EXPECT_NEAR(spread.covered_t, 0.95, 0.012);
}

TEST(Ensemble, StudentTFactorMatchesTablesAndCoversForSmallN) {
  // Table values of t_nu(0.975).
  EXPECT_NEAR(student_t95(1), 12.706204736, 1e-6);
  EXPECT_NEAR(student_t95(2), 4.302652730, 1e-6);
  EXPECT_NEAR(student_t95(9), 2.262157163, 1e-6);
  EXPECT_NEAR(student_t95(30), 2.042272456, 1e-6);
  EXPECT_TRUE(std::isnan(student_t95(0)));
  const Spread s = spread_of({1.0, 2.0, 4.0});
  EXPECT_NEAR(s.t95, student_t95(2), 1e-15);
  EXPECT_NEAR(s.half_width_95, student_t95(2) * s.se, 1e-15);
  EXPECT_TRUE(std::isnan(spread_of({1.0}).half_width_95));
  // 2 and 3 replicates, where +-2 s.e. covers far less than 95 % (70.5 % and 81.6 %: the
  // probability that |t_1| <= 2 and |t_2| <= 2).
  for (int n : {2, 3}) {
    const Drawn d = draw(0.0, 0.2, n, 4000, 20 + n);
    EXPECT_NEAR(d.covered, n == 2 ? 0.705 : 0.816, 0.02) << n;
    EXPECT_NEAR(d.covered_t, 0.95, 0.012) << n;
  }
}

}  // namespace
}  // namespace fingering::ensemble
