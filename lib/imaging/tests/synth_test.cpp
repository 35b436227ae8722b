// The synthetic generator: its model against independent evaluations, and the extraction
// against the generator's ground truth on textured, noisy frames with highlights (files,
// options and modes: synth_files_test.cpp).
#include "fingering/imaging/synth.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/imgcodecs.hpp>

#include "fingering/core/error.hpp"
#include "fingering/imaging/frame_source.hpp"
#include "fingering/imaging/interface.hpp"
#include "fingering/testing/input_error.hpp"
#include "synth_fixtures.hpp"

namespace fingering::imaging {
namespace {

namespace fs = std::filesystem;
using test_fixtures::small_options;

ExtractOptions extraction_for(const SynthOptions& s) {
  ExtractOptions e;
  e.px_per_m = s.px_per_m;
  e.roi = interior_roi(s);
  e.wall_px = 10;
  e.heavy = s.heavy;
  return e;
}

// RMS of extracted minus true z over the analysed columns, in px.
double rms_px(const Interface& f, const SynthTruth& truth, double px_per_m) {
  EXPECT_EQ(f.z_m.size(), truth.z_m.size());
  double sum = 0.0;
  for (std::size_t j = 0; j < truth.z_m.size(); ++j) {
    const double d = (f.z_m[j] - truth.z_m[j]) * px_per_m;
    sum += d * d;
  }
  return std::sqrt(sum / static_cast<double>(truth.z_m.size()));
}

TEST(SynthModel, PlateauThenExponentialWithExactOnset) {
  const SynthMode m{3.0, 1.7, 2e-6, 1.5e-4, 0.0};
  const double t_on = std::log(1.5e-4 / 2e-6) / 1.7;
  EXPECT_DOUBLE_EQ(m.onset_s(), t_on);
  EXPECT_NEAR(m.amplitude_m(t_on), std::sqrt(2.0) * 1.5e-4, 1e-15);  // plateau meets exponential
  EXPECT_DOUBLE_EQ(m.amplitude_m(0.0), std::hypot(1.5e-4, 2e-6));    // on the plateau
  const double late = t_on + 4.0;
  EXPECT_NEAR(m.amplitude_m(late) / (2e-6 * std::exp(1.7 * late)), 1.0, 1e-6);
  EXPECT_DOUBLE_EQ(m.k_per_m(0.2), 15.0);  // 0.015 mm^-1
}

TEST(SynthModel, PaperLikeRatesFollowEquationTen) {
  // Eq. (10) with eta_H = eta_L: n^2 + B K^2 n - G K = 0, solved here directly with K in rad/m
  // for an L = 200 mm box and B, G chosen so the peak is n_c = 1.7 at mode 3.
  const double L = 0.2;
  const double Kc = 2.0 * std::numbers::pi * 3.0 / L;
  const double B = 1.7 / (Kc * Kc);
  const double G = 2.0 * 1.7 * 1.7 / Kc;
  for (double m : {1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.5}) {
    const double K = 2.0 * std::numbers::pi * m / L;
    const double b = B * K * K;
    const double n = 0.5 * (-b + std::sqrt(b * b + 4.0 * G * K));
    EXPECT_NEAR(paper_like_rate(m), n, 1e-12) << "mode " << m;
  }
  EXPECT_DOUBLE_EQ(paper_like_rate(3.0), 1.7);
  EXPECT_LT(paper_like_rate(2.9), 1.7);
  EXPECT_LT(paper_like_rate(3.1), 1.7);

  // The box family: modes 2..6, k_c at mode 3, onsets 3.0 (k_c) .. 3.7 s.
  const std::vector<SynthMode> modes = paper_like_modes(5, 1.7, 3.0, 3.0, 1.5e-4, ModeBasis::kBox);
  ASSERT_EQ(modes.size(), 5u);
  EXPECT_DOUBLE_EQ(modes[1].m, 3.0);
  EXPECT_NEAR(modes[1].onset_s(), 3.0, 1e-12);
  for (const SynthMode& m : modes) {
    EXPECT_FALSE(m.wall);
    EXPECT_GE(m.onset_s(), 3.0 - 1e-12);
    EXPECT_LE(m.onset_s(), 3.7);
    EXPECT_LE(m.n_per_s, 1.7);
  }
  EXPECT_NE(paper_like_modes(6)[0].phase_rad, modes[0].phase_rad);
  EXPECT_EQ(modes_basis_name(modes), "box");
}

TEST(SynthModel, DefaultModesAreWallModesWithTheBoxModesKc) {
  // The default (a bed between side walls): wall modes whose k are the box modes' 2..6 plus the
  // odd w3 that no periodic interface has; k_c and n(k_c) as in the box family.
  const std::vector<SynthMode> wall = paper_like_modes(5);
  const std::vector<SynthMode> box = paper_like_modes(5, 1.7, 3.0, 3.0, 1.5e-4, ModeBasis::kBox);
  ASSERT_EQ(wall.size(), 6u);
  EXPECT_EQ(modes_basis_name(wall), "wall");
  EXPECT_DOUBLE_EQ(wall[0].m, 3.0);
  const double L = 0.2;
  for (std::size_t i = 1; i < wall.size(); ++i) {
    EXPECT_TRUE(wall[i].wall);
    EXPECT_DOUBLE_EQ(wall[i].k_per_m(L), box[i - 1].k_per_m(L)) << "mode " << wall[i].m;
    EXPECT_DOUBLE_EQ(wall[i].n_per_s, box[i - 1].n_per_s) << "mode " << wall[i].m;
  }
  // k_c: w6 (k = 3 / L) is the fastest, onset 3.0 s; w3 (k = 1.5 / L) grows at f(1/2) n_c.
  const auto fastest =
      std::max_element(wall.begin(), wall.end(), [](const SynthMode& a, const SynthMode& b) {
        return a.n_per_s < b.n_per_s;
      });
  EXPECT_DOUBLE_EQ(fastest->m, 6.0);
  EXPECT_NEAR(fastest->onset_s(), 3.0, 1e-12);
  EXPECT_NEAR(wall[0].n_per_s, 1.7 * (-0.125 + std::sqrt(1.0 / 64.0 + 1.0)), 1e-12);
  std::vector<SynthMode> mixed = wall;
  mixed[0].wall = false;
  EXPECT_EQ(modes_basis_name(mixed), "mixed");
}

TEST(SynthModel, TruthIsTheCosineSumAtColumnCentres) {
  const SynthOptions o = small_options();
  const std::size_t frame = 70;
  const double t = 70.0 / 20.0;
  const SynthTruth truth = truth_columns(o, frame, 10);
  const double L = 0.1;  // (408 - 8) px / 4000 px/m
  EXPECT_DOUBLE_EQ(box_width_m(o), L);
  ASSERT_EQ(truth.z_m.size(), 380u);
  for (std::size_t j = 0; j < truth.z_m.size(); j += 37) {
    const double x = (10.0 + static_cast<double>(j) + 0.5) / 4000.0;
    double z = 0.03;  // mid-height of 60 mm
    for (const SynthMode& m : o.modes) {
      const double e = m.a0_m * std::exp(m.n_per_s * t);
      z += std::sqrt(m.plateau_m * m.plateau_m + e * e) *
           std::cos(2.0 * std::numbers::pi * m.m * x / L + m.phase_rad);
    }
    EXPECT_DOUBLE_EQ(truth.x_m[j], x);
    EXPECT_NEAR(truth.z_m[j], z, 1e-12);
    EXPECT_EQ(truth.overhang[j], 0);
  }
}

TEST(SynthModel, WallModeHasZeroSlopeAtTheWallsAndHalfTheBoxWavenumber) {
  SynthOptions o;
  SynthMode m;
  m.m = 5;
  m.wall = true;
  m.plateau_m = 1e-3;
  m.a0_m = 1e-9;
  o.modes = {m};
  const double L = box_width_m(o);
  EXPECT_DOUBLE_EQ(m.k_per_m(L), 5 / (2 * L));
  const double h = 1e-7;
  for (double x : {0.0 + h, L - h}) {
    const double slope = (model_z_m(o, x + h, 0) - model_z_m(o, x - h, 0)) / (2 * h);
    EXPECT_NEAR(slope, 0.0, 1e-3) << x;
  }
  // cos(5 pi x / L): +a at the left wall, -a at the right (odd m).
  EXPECT_NEAR(model_z_m(o, 0, 0) - mean_height_m(o), 1e-3, 1e-9);
  EXPECT_NEAR(model_z_m(o, L, 0) - mean_height_m(o), -1e-3, 1e-9);
}

TEST(SynthModel, FluctuationsAreAr1WithTheRequestedRmsAndCorrelation) {
  SynthOptions o;
  o.fps = 25;
  o.frames = 2000;
  o.fluct_rms_m = 3e-4;
  o.fluct_tau_s = 0.4;
  o.fluct_modes = 4;
  const auto last = fluctuation_m(o, 1999);
  ASSERT_EQ(last.size(), 4u);
  // Replay the series of coefficient 0 (fluctuation_m replays from frame 0; a few hundred frames
  // are enough for the statistics).
  std::vector<double> x;
  for (std::size_t f = 0; f < 600; ++f) x.push_back(fluctuation_m(o, f)[0]);
  double mean = 0, var = 0, cov = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    var += (x[i] - mean) * (x[i] - mean);
    if (i > 0) cov += (x[i] - mean) * (x[i - 1] - mean);
  }
  const double sd_expected = 3e-4 * std::sqrt(2.0 / 4);
  EXPECT_NEAR(std::sqrt(var / static_cast<double>(x.size())), sd_expected, 0.3 * sd_expected);
  EXPECT_NEAR(cov / var, std::exp(-1.0 / (25 * 0.4)), 0.06);
  o.fluct_tau_s = 0;
  std::vector<double> w;
  for (std::size_t f = 0; f < 400; ++f) w.push_back(fluctuation_m(o, f)[1]);
  double c = 0, v = 0;
  for (std::size_t i = 1; i < w.size(); ++i) {
    c += w[i] * w[i - 1];
    v += w[i] * w[i];
  }
  EXPECT_NEAR(c / v, 0.0, 0.15);
}

TEST(SynthRender, DeterministicPerFrameAndSeed) {
  const SynthOptions o = small_options();
  const cv::Mat a = render_frame(o, 30);
  const cv::Mat b = render_frame(o, 30);
  EXPECT_EQ(cv::countNonZero(a != b), 0);
  SynthOptions other = o;
  other.seed = 43;
  EXPECT_GT(cv::countNonZero(render_frame(other, 30) != a), static_cast<int>(a.total() / 2));
  EXPECT_GT(cv::countNonZero(render_frame(o, 31) != a), static_cast<int>(a.total() / 2));
  EXPECT_EQ(a.type(), CV_8UC1);
  EXPECT_EQ(a.size(), cv::Size(408, 240));
  // Dark side walls: the first and last wall_px columns are near-black.
  EXPECT_LT(cv::mean(a(cv::Rect(0, 0, 4, 240)))[0], 30.0);
  EXPECT_LT(cv::mean(a(cv::Rect(404, 0, 4, 240)))[0], 30.0);
  // Saturated highlights also in the dark (light-particle) bottom rows.
  EXPECT_GT(cv::countNonZero(a(cv::Rect(4, 200, 400, 40)) == 255), 0);
}

TEST(SynthRender, GrainsMoveWithTheInterface) {
  // The grains are the material: each moves with the interface's displacement field, so the
  // detection error (detected minus true z) is frozen in the material and the same in every
  // frame, while the interface moves by more than two heavy grain rows (0.92 mm). Everything
  // drawn per frame is switched off (jitter, sizes, greys, noise, highlights), so what changes
  // is the model alone. A lattice fixed in the frame, the interface passing through it, gives
  // an error that changes with the interface's position.
  SynthOptions o = small_options();
  o.modes = {{1.5, 1.0, 0.3e-3, 0.3e-3, 0.4}};  // a 0.42 mm at frame 0, 2.2 mm at frame 40
  o.jitter = 0.0;
  o.polydispersity = 0.0;
  o.heavy_grey_sd = 0.0;
  o.light_grey_sd = 0.0;
  o.noise_sd = 0.0;
  o.highlights_per_mpx = 0.0;
  const ExtractOptions e = extraction_for(o);
  const auto error_px = [&](std::size_t frame) {
    const Interface f = extract_interface(render_frame(o, frame), e);
    const SynthTruth truth = truth_columns(o, frame, 10);
    EXPECT_EQ(f.status, FrameStatus::kOk);
    std::vector<double> err(truth.z_m.size());
    for (std::size_t j = 0; j < err.size(); ++j) err[j] = (f.z_m[j] - truth.z_m[j]) * o.px_per_m;
    return err;
  };
  const std::vector<double> e0 = error_px(0);
  const std::vector<double> e1 = error_px(40);
  double moved = 0.0;
  double change = 0.0;
  double level = 0.0;
  const double L = box_width_m(o);
  for (std::size_t j = 0; j < e0.size(); ++j) {
    const double x = (10.0 + static_cast<double>(j) + 0.5) / o.px_per_m;
    moved = std::max(moved, std::abs(model_z_m(o, x, 2.0) - model_z_m(o, x, 0.0)) * o.px_per_m);
    change += (e1[j] - e0[j]) * (e1[j] - e0[j]);
    level += e0[j] * e0[j];
  }
  change = std::sqrt(change / static_cast<double>(e0.size()));
  level = std::sqrt(level / static_cast<double>(e0.size()));
  EXPECT_NEAR(L, 0.1, 1e-12);
  EXPECT_GT(moved, 7.0);  // px: the crests moved by two heavy rows
  EXPECT_GT(level, 0.5);  // px: there is an error to keep
  // px: and it is kept. 0.63 px rms of 1.74 (the discs' edges quantised to pixels at sub-pixel
  // moves, the texture's strain k a = 0.2); with the advection off 1.71 px of 1.30.
  EXPECT_LT(change, 1.0);
  EXPECT_LT(change, 0.5 * level);
}

TEST(SynthExtract, MatchesTruthWithinAGrainOnTexturedNoisyFrames) {
  const SynthOptions o = small_options();
  const double d_light_px = o.d_light_m * o.px_per_m;  // 6.8 px
  InterfaceExtractor extract(extraction_for(o));
  for (std::size_t frame : {0u, 40u, 70u, 99u}) {
    const cv::Mat img = render_frame(o, frame);
    const Interface f = extract(img);
    EXPECT_EQ(f.status, FrameStatus::kOk) << "frame " << frame;
    const double rms = rms_px(f, truth_columns(o, frame, 10), o.px_per_m);
    EXPECT_LT(rms, 1.0 * d_light_px) << "frame " << frame;
    // Otsu's level lies between the two phases' grey levels.
    EXPECT_GT(f.threshold, o.light_grey);
    EXPECT_LT(f.threshold, o.heavy_grey);
    EXPECT_EQ(f.overhang_columns, 0u) << "frame " << frame;
  }
}

TEST(SynthExtract, FramesOfOnePhaseAreReported) {
  SynthOptions o = small_options();
  o.modes = {{3.0, 1.0, 1e-7, 1e-4, 0.0}};  // 0.4 px of plateau only
  const ExtractOptions e = extraction_for(o);
  const Interface two = extract_interface(render_frame(o, 0), e);
  EXPECT_EQ(two.status, FrameStatus::kOk);
  EXPECT_GT(two.contrast, 4.0);
  EXPECT_FALSE(two.low_contrast);
  // Interface at the bottom edge (all heavy) or the top edge (all light): Otsu still splits the
  // grain texture, and some columns would look valid, but the split has no contrast.
  for (double z0 : {0.0, o.height_px / o.px_per_m}) {
    o.z0_m = z0;
    const Interface one = extract_interface(render_frame(o, 0), e);
    EXPECT_EQ(one.status, FrameStatus::kNoInterface) << "z0 " << z0;
    EXPECT_TRUE(one.low_contrast);
    EXPECT_LT(one.contrast, 3.0);
    EXPECT_GT(one.contrast, 1.5);
  }
}

TEST(SynthExtract, PapersColumnRuleNeedsAClosingOnGrainTextures) {
  const SynthOptions o = small_options();
  const cv::Mat img = render_frame(o, 70);
  const SynthTruth truth = truth_columns(o, 70, 10);
  ExtractOptions e = extraction_for(o);
  e.rule = InterfaceRule::kColumn;
  const double raw = rms_px(extract_interface(img, e), truth, o.px_per_m);
  e.close_px = 7;  // ~1.5 heavy grain diameters fills the gaps between heavy grains
  const double closed = rms_px(extract_interface(img, e), truth, o.px_per_m);
  EXPECT_GT(raw, 10.0 * closed);  // gaps between grains stop the raw scan early
  EXPECT_LT(closed, o.d_light_m * o.px_per_m);
}

TEST(SynthExtract, HeavyDarkFramesInvertCorrectly) {
  SynthOptions o = small_options();
  o.heavy = HeavyPhase::kDark;
  const cv::Mat img = render_frame(o, 70);
  // Heavy on top is dark now.
  EXPECT_LT(cv::mean(img(cv::Rect(20, 0, 360, 20)))[0], 100.0);
  ExtractOptions e = extraction_for(o);
  const Interface f = extract_interface(img, e);
  EXPECT_EQ(f.status, FrameStatus::kOk);
  EXPECT_LT(rms_px(f, truth_columns(o, 70, 10), o.px_per_m), o.d_light_m * o.px_per_m);
  // The wrong phase finds no heavy layer on top: only a few columns under highlights that touch
  // the top row see a "heavy" speck there.
  e.heavy = HeavyPhase::kBright;
  const Interface wrong = extract_interface(img, e);
  EXPECT_NE(wrong.status, FrameStatus::kOk);
  EXPECT_LT(wrong.valid_columns, wrong.z_m.size() / 20);
  e.open_px = 5;  // an opening removes those specks: nothing is left
  EXPECT_EQ(extract_interface(img, e).status, FrameStatus::kNoInterface);
}

TEST(SynthExtract, SixteenBitFramesWork) {
  SynthOptions o = small_options();
  o.bit_depth = 16;
  const cv::Mat img = render_frame(o, 70);
  ASSERT_EQ(img.type(), CV_16UC1);
  const Interface f = extract_interface(img, extraction_for(o));
  EXPECT_EQ(f.status, FrameStatus::kOk);
  EXPECT_GT(f.threshold, 257.0 * o.light_grey);  // 16-bit units
  EXPECT_LT(f.threshold, 257.0 * o.heavy_grey);
  EXPECT_LT(rms_px(f, truth_columns(o, 70, 10), o.px_per_m), o.d_light_m * o.px_per_m);
}

TEST(SynthExtract, MushroomCapIsReportedAsOverhang) {
  SynthOptions o = small_options();
  // One deep finger: 1.5 cycles with phase -pi/2 put the only minimum at x = L/2, 25 mm deep.
  o.modes = {{1.5, 1.0, 25e-3, 0.1e-3, -std::numbers::pi / 2.0}};
  o.overhang = true;
  o.height_px = 320;  // z0 = 40 mm: the tip at 15 mm, the cap's bottom at 12 mm
  const std::size_t frame = 0;
  const SynthCap cap = overhang_cap(o, 0.0);
  ASSERT_TRUE(cap.present);
  EXPECT_NEAR(cap.x_m, 0.05, 1.0 / o.px_per_m);
  const SynthTruth truth = truth_columns(o, frame, 10);
  std::size_t truth_count = 0;
  for (auto v : truth.overhang) truth_count += v;
  ASSERT_GT(truth_count, 20u);

  // Default overhang_min_m (3 mm): grain-scale notches on the steep flanks do not count.
  const Interface f = extract_interface(render_frame(o, frame), extraction_for(o));
  const double grain = o.d_light_m;
  std::size_t hits = 0;
  std::size_t left = 0;
  std::size_t right = 0;
  for (std::size_t j = 0; j < f.overhang.size(); ++j) {
    if (!f.overhang[j]) continue;
    // Every flagged column lies under the cap (give or take a grain), and the column is
    // multi-valued there: the deepest heavy lies below the first crossing.
    EXPECT_LT(std::abs(f.x_m[j] - cap.x_m), cap.half_width_m + grain) << j;
    EXPECT_LT(f.z_deepest_m[j], f.z_m[j] - grain);
    if (truth.overhang[j]) ++hits;
    (f.x_m[j] < cap.x_m ? left : right) += 1;
  }
  // Both sides of the stem; not all true columns, because the 3 mm opening drops those where
  // the light wedge above the cap is thinner than that.
  EXPECT_GE(left, 5u);
  EXPECT_GE(right, 5u);
  EXPECT_GE(hits, truth_count / 3);
  EXPECT_GE(hits + 3, f.overhang_columns);
}
}  // namespace
}  // namespace fingering::imaging
