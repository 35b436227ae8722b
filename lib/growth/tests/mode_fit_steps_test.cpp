// The steps of the mode fit (mode_fit_steps.hpp) and the GLS statistics under it (gls.hpp), each
// on inputs whose answer is known by construction.
#include "fingering/growth/mode_fit_steps.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fingering/growth/gls.hpp"

namespace fingering::growth {
namespace {

std::vector<double> times(double dt, std::size_t count) {
  std::vector<double> t(count);
  for (std::size_t i = 0; i < count; ++i) t[i] = dt * static_cast<double>(i);
  return t;
}

TEST(Gls, LineAndMedianStepAreExact) {
  const std::vector<double> x = {0, 1, 2, 4}, y = {1, 3, 5, 9};
  const detail::Line l = detail::fit_line(x, y);
  EXPECT_NEAR(l.intercept, 1.0, 1e-12);
  EXPECT_NEAR(l.slope, 2.0, 1e-12);
  EXPECT_NEAR(l.sse, 0.0, 1e-20);
  const std::vector<double> t = {0.0, 0.1, 0.3, 0.4, 0.5};  // steps 0.1 0.2 0.1 0.1
  EXPECT_NEAR(detail::median_step(t), 0.1, 1e-12);
}

TEST(Gls, LagOneAndItsShortSeriesInverse) {
  // lag1 of (1, -1, 1, -1): sum e_i e_{i-1} / sum e_i^2 = -3 / 4.
  EXPECT_DOUBLE_EQ(detail::lag1({1, -1, 1, -1}), -0.75);
  // The inverse of the expected estimate returns the correlation it came from.
  for (double rho : {0.3, 0.7, 0.9}) {
    const double r = detail::expected_lag1(rho, 40);
    EXPECT_LT(r, rho);  // biased low for a short series with a line removed
    EXPECT_NEAR(detail::unbiased_lag1(r, 40, 0.98), rho, 1e-6) << rho;
  }
  // White noise, line removed: E[r_1] is negative (about -(1 + 3 * 0) / N to first order).
  EXPECT_LT(detail::expected_lag1(0.0, 40), 0.0);
  EXPECT_GT(detail::expected_lag1(0.0, 40), -2.0 / 40);
}

TEST(Gls, ExactExponentialIsRecovered) {
  const auto t = times(0.04, 30);
  const double c = std::log(1e-5), n = 1.3, p2 = 1e-12;
  std::vector<double> a(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) a[i] = std::sqrt(std::exp(2 * c + 2 * n * t[i]) + p2);
  detail::GlsInput in;
  in.t = t;
  in.a = a;
  in.p2_sub = p2;
  in.q = 0.5 * p2;
  in.dt = 0.04;
  const detail::Gls g = detail::fit_gls(in, 0.98, detail::Corr{0.0, 1.0});
  ASSERT_TRUE(g.ok);
  EXPECT_NEAR(g.n, n, 1e-8);
  EXPECT_NEAR(g.c, c, 1e-8);
}

TEST(ModeFitSteps, CutAtTheAmplitudeLimitOrTheLinearEnd) {
  const auto t = times(1.0, 10);
  std::vector<double> a = {1, 1, 1, 2, 4, 8, 16, 32, 64, 128};
  FitOptions o;
  o.max_amplitude_per_wavelength = 0.4;
  const double k = 0.4 / 16.0;  // limit 16: reached at sample 6
  const steps::LinearCut c = steps::cut_linear(t, a, k, o, std::nullopt);
  EXPECT_EQ(c.end, 6u);
  EXPECT_TRUE(c.reached_nonlinear);
  const steps::LinearCut e = steps::cut_linear(t, a, k, o, 4.5);  // regime ends first
  EXPECT_EQ(e.end, 5u);
  EXPECT_FALSE(e.reached_nonlinear);
  EXPECT_EQ(steps::cut_linear(t, a, 1e-6, o, std::nullopt).end, 10u);
}

TEST(ModeFitSteps, HingeFindsTheBreakOfAConstantAndALine) {
  // ln A = 0 before sample 10, then 1 + 0.5 (t - t_10): only b = 10 fits with zero residual.
  const auto t = times(0.1, 30);
  std::vector<double> a(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) a[i] = i < 10 ? 1.0 : std::exp(1 + 0.5 * (t[i] - 1.0));
  EXPECT_EQ(steps::hinge_breakpoint(t, a, 30, 3, 8), 10u);
  EXPECT_EQ(steps::hinge_breakpoint(t, a, 10, 3, 8), 0u);  // too short for both parts
}

TEST(ModeFitSteps, PlateauStatisticsAreTheSampleMoments) {
  const auto t = times(0.04, 60);
  // A plateau that wobbles by 20 % for 30 samples, then a jump and exponential growth.
  std::vector<double> a(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    a[i] = i < 30 ? 1e-4 * (1 + 0.2 * std::sin(1.3 * static_cast<double>(i)))
                  : 1e-4 * std::exp(2.0 * (t[i] - t[30]) + 1.5);
  }
  const steps::Plateau p = steps::fit_plateau(t, a, 60, FitOptions{}, std::nullopt);
  ASSERT_EQ(p.samples, 30u);
  double m = 0, m2 = 0;
  for (std::size_t i = 0; i < 30; ++i) {
    m += a[i] / 30;
    m2 += a[i] * a[i] / 30;
  }
  EXPECT_NEAR(p.level_m, m, 1e-15);
  EXPECT_NEAR(p.power_m2, m2, 1e-20);
  EXPECT_GT(p.level_stderr_m, 0.0);
  EXPECT_GT(p.power_stderr_m2, 0.0);
  EXPECT_DOUBLE_EQ(p.end_s, t[30]);
}

TEST(ModeFitSteps, WindowStartsWhereTheAmplitudeStaysAboveTheFactor) {
  //                          0  1  2    3  4  5  6  7
  const std::vector<double> a = {1, 1, 2.5, 1, 3, 4, 8, 9};
  EXPECT_EQ(steps::window_start(a, 2.0, 1.0, 2, 8), 4u);  // 2.5 at index 2 dips back below
  EXPECT_EQ(steps::window_start(a, 2.0, 1.0, 5, 8), 5u);  // never before the plateau's end
  const auto t = times(0.5, 8);
  steps::Plateau p;
  p.samples = 2;
  p.level_m = 1.0;
  FitOptions o;
  const steps::Window w = steps::choose_window(t, a, p, 8, o);
  EXPECT_EQ(w.begin, 4u);
  EXPECT_EQ(w.end, 8u);
  EXPECT_FALSE(w.user);
  o.window_start_s = 1.0;
  o.window_end_s = 2.5;
  const steps::Window u = steps::choose_window(t, a, p, 8, o);
  EXPECT_TRUE(u.user);
  EXPECT_EQ(u.begin, 2u);
  EXPECT_EQ(u.end, 6u);
  EXPECT_EQ(u.count(), 4u);
}

TEST(ModeFitSteps, GrowthFitRecoversACleanRate) {
  const auto t = times(0.04, 120);
  const double p0 = 2e-4, n = 1.5, a0 = p0 * std::exp(-n * 2.0);
  std::vector<double> a(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double s = a0 * std::exp(n * t[i]);
    a[i] = std::sqrt(p0 * p0 + s * s);
  }
  const FitOptions o;
  const steps::Plateau p = steps::fit_plateau(t, a, 120, o, std::nullopt);
  const steps::Window w = steps::choose_window(t, a, p, 120, o);
  ASSERT_GE(w.count(), 20u);
  const steps::Growth g = steps::fit_growth(t, a, p, w, 120, o);
  ASSERT_TRUE(g.gls.ok);
  EXPECT_NEAR(g.gls.n, n, 0.01 * n);
  EXPECT_GE(g.window_spread, 0.0);
  EXPECT_LT(g.window_spread, 0.02 * n);
}

TEST(ModeFitSteps, OnsetIsTheIntersectionWithTheDeltaMethodError) {
  // P = e, A0 = e^-2, n = 0.5: e = e^-2 e^{0.5 t} at t = 6.
  const steps::Onset o = steps::plateau_onset(std::exp(1.0), 0.0, -2.0, 0.0, 0.0, 0.5, 0.0);
  EXPECT_NEAR(o.onset_s, 6.0, 1e-12);
  EXPECT_NEAR(o.stderr_s, 0.0, 1e-15);
  // Each variance alone: d t / d ln P = 1 / n, d t / d ln A0 = -1 / n, d t / d n = -t / n.
  EXPECT_NEAR(steps::plateau_onset(std::exp(1.0), 0.04, -2.0, 0, 0, 0.5, 0).stderr_s, 0.4, 1e-12);
  EXPECT_NEAR(steps::plateau_onset(std::exp(1.0), 0, -2.0, 0.04, 0, 0.5, 0).stderr_s, 0.4, 1e-12);
  EXPECT_NEAR(steps::plateau_onset(std::exp(1.0), 0, -2.0, 0, 0, 0.5, 1e-4).stderr_s,
              6.0 / 0.5 * 0.01,
              1e-12);
  // Correlated ln A0 and n: var = (var_c + t^2 var_n + 2 t cov) / n^2.
  const double v = (0.01 + 36 * 1e-4 + 2 * 6 * 5e-4) / 0.25;
  EXPECT_NEAR(steps::plateau_onset(std::exp(1.0), 0, -2.0, 0.01, 5e-4, 0.5, 1e-4).stderr_s,
              std::sqrt(v),
              1e-12);
}

}  // namespace
}  // namespace fingering::growth
