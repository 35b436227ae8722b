#include "fingering/growth/interface_analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "fingering/core/error.hpp"
#include "fingering/testing/input_error.hpp"
#include "fingering/theory/dispersion.hpp"
#include "fingering/theory/viscosity.hpp"

namespace fingering::growth {
namespace {

constexpr double kPi = std::numbers::pi;

struct TrueMode {
  int m;       // box mode number
  double n;    // growth rate, 1/s
  double ton;  // onset, s
};

// z(x, t) over a 0.2 m box sampled at 1000 column centres with 10 columns cut at each wall (so
// the box modes do not fit the analysed window), modes with plateau p and distinct rates.
InterfaceHistory make_history(const std::vector<TrueMode>& modes,
                              double p,
                              double noise_m,
                              std::size_t frames = 200,
                              double dt = 0.04) {
  InterfaceHistory h;
  h.box_width_m = 0.2;
  h.periodic_x = true;  // box modes with phases: the periodic basis
  for (int i = 10; i < 990; ++i) h.x_m.push_back((i + 0.5) * 0.2 / 1000);
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g(0.0, noise_m);
  for (std::size_t t = 0; t < frames; ++t) {
    const double time = dt * static_cast<double>(t);
    h.time_s.push_back(time);
    for (double x : h.x_m) {
      double z = 0.1;
      for (const auto& md : modes) {
        const double a0 = p * std::exp(-md.n * md.ton);
        const double a = std::sqrt(p * p + std::pow(a0 * std::exp(md.n * time), 2));
        z += a * std::cos(2 * kPi * md.m * x / h.box_width_m + 0.3 * md.m);
      }
      h.z_m.push_back(z + g(rng));
    }
  }
  return h;
}

const std::vector<TrueMode> kModes = {{2, 1.1, 3.0}, {3, 1.7, 3.0}, {4, 1.4, 3.0}, {6, 0.8, 3.0}};

TEST(InterfaceAnalysis, RecoversPerModeRatesAndKcOnCroppedWindow) {
  const auto h = make_history(kModes, 3e-4, 5e-5);
  AnalysisOptions o;
  o.max_k_per_m = 10 / 0.2;  // modes 1..10
  const auto a = analyse_interfaces(h, o);
  ASSERT_EQ(a.spectra.k_per_m.size(), 10u);
  ASSERT_TRUE(a.growth.kc_index.has_value());
  EXPECT_EQ(*a.growth.kc_index, 2u);  // mode 3
  EXPECT_NEAR(a.growth.kc()->k_per_m, 15.0, 1e-9);
  for (const auto& md : kModes) {
    const auto& f = a.growth.modes[static_cast<std::size_t>(md.m - 1)];
    ASSERT_EQ(f.status, ModeStatus::kGrew) << "mode " << md.m << ": " << f.note;
    EXPECT_NEAR(f.n_per_s, md.n, 0.03 * md.n) << "mode " << md.m;
    EXPECT_NEAR(f.onset_s, md.ton, 0.3) << "mode " << md.m;
  }
  for (int m : {1, 5, 7, 8, 9, 10}) {
    EXPECT_NE(a.growth.modes[static_cast<std::size_t>(m - 1)].status, ModeStatus::kGrew) << m;
  }
  EXPECT_EQ(a.dispersion.size(), kModes.size());
  ASSERT_TRUE(a.theory.available);
  EXPECT_NEAR(a.theory.lambda_c_m, 0.2 / 3, 1e-9);
  // Eq. (12) inverse from the measured lambda_c, computed independently here.
  const theory::Bed bed;
  const double lam = 0.2 / 3;
  const double sum =
      std::sqrt(std::pow(lam / (2 * kPi), 3) * bed.phi * bed.phi *
                (bed.rho_heavy * bed.rho_heavy - bed.rho_light * bed.rho_light) * bed.g / 8);
  EXPECT_NEAR(a.theory.eta_from_lambda_pa_s, sum / 2, 1e-6 * sum);
  EXPECT_TRUE(a.theory.fitted.ok);
  EXPECT_GT(a.theory.fitted.eta_light_pa_s, 0.0);
}

TEST(InterfaceAnalysis, PlainFitIsBiasedLowForASlowMode) {
  // The slow mode 6 spans only ~2 e-folds before mode 3 ends the linear regime; fitting A itself
  // (the paper's plain fit) lets the plateau, which adds in quadrature, bias n low by ~6 %.
  const auto h = make_history(kModes, 3e-4, 5e-5);
  AnalysisOptions o;
  o.max_k_per_m = 10 / 0.2;
  o.fit.subtract_plateau = false;
  const auto a = analyse_interfaces(h, o);
  const auto& f = a.growth.modes[5];
  ASSERT_EQ(f.status, ModeStatus::kGrew);
  EXPECT_LT(f.n_per_s, 0.97 * 0.8);
  EXPECT_GT(f.n_per_s, 0.85 * 0.8);
}

TEST(InterfaceAnalysis, PlainWindowFftFallsIntoTheLeakageTrap) {
  // Without the box basis, the dominant mode leaks into every bin of the cropped window, so the
  // neighbouring bins appear to grow at nearly n(k_c) and the measured dispersion flattens.
  // A little measurement noise (1 um): without any, round-off in the other modes grows with
  // the dominant one and counts as growth.
  const auto h = make_history({{3, 1.7, 3.0}}, 3e-4, 1e-6);
  AnalysisOptions box, fft;
  box.max_k_per_m = fft.max_k_per_m = 10 / 0.2;
  fft.spectrum.basis = spectral::Basis::kWindowFft;
  fft.auto_basis = false;
  const auto a_box = analyse_interfaces(h, box);
  const auto a_fft = analyse_interfaces(h, fft);
  std::size_t grew_box = 0, grew_fft = 0;
  for (const auto& f : a_box.growth.modes) grew_box += f.status == ModeStatus::kGrew;
  for (const auto& f : a_fft.growth.modes) grew_fft += f.status == ModeStatus::kGrew;
  EXPECT_EQ(grew_box, 1u);
  EXPECT_GT(grew_fft, 3u);
}

TEST(InterfaceAnalysis, DispersionFitRecoversTheViscosityOfEq8Data) {
  // Rates drawn from Eq. (8) itself with eta = 0.5 Pa s: the fit must return that eta.
  const theory::Bed bed = theory::with_viscosity(theory::Bed{}, 0.5);
  std::vector<DispersionPoint> pts;
  for (double k : {5.0, 10.0, 15.0, 20.0, 30.0}) {
    const double n = theory::growth_rate(theory::Model::kEq8, bed, 2 * kPi * k).n;
    pts.push_back({k, n, 0.02 * n});
  }
  const EtaFit f = fit_eta_eq8(pts, theory::Bed{});
  ASSERT_TRUE(f.ok) << f.note;
  EXPECT_NEAR(f.eta_light_pa_s, 0.5, 1e-4);
  EXPECT_LT(f.chi2, 1e-6);
  for (double r : f.residual_per_s) EXPECT_NEAR(r, 0.0, 1e-4);
}

TEST(InterfaceAnalysis, NoGrowthIsAResultNotAnError) {
  const auto h = make_history({}, 3e-4, 2e-4, 60);
  const auto a = analyse_interfaces(h, {});
  EXPECT_FALSE(a.growth.kc_index.has_value());
  EXPECT_FALSE(a.theory.available);
  EXPECT_FALSE(a.theory.note.empty());
}

TEST(InterfaceAnalysis, InvalidColumnsAreFilledAndAllInvalidIsAnError) {
  auto h = make_history({{3, 1.7, 3.0}}, 3e-4, 0.0, 60);
  h.valid.assign(h.z_m.size(), 1);
  for (std::size_t i = 100; i < 110; ++i) h.valid[5 * h.columns() + i] = 0;
  const auto a = analyse_interfaces(h, {});
  EXPECT_EQ(a.filled_columns[5], 10u);
  EXPECT_EQ(a.filled_columns[4], 0u);
  for (std::size_t i = 0; i < h.columns(); ++i) h.valid[7 * h.columns() + i] = 0;
  EXPECT_INPUT_ERROR(analyse_interfaces(h, {}),
                     "interface at t = 0.28 s: no column has an interface (all one phase?)");
}

}  // namespace
}  // namespace fingering::growth
