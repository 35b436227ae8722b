// phases::render_frames: the frames of a run with a known growing interface, written through
// particles' HDF5 snapshot writer, read back by the image front end (open_frames +
// extract_history), give the same interface and the same k_c and n(k_c) as the dump front end
// (dumps::analyse) on the particles, and both recover the known growth.
#include "fingering/phases/frames.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "fingering/dumps/dumps.hpp"
#include "fingering/growth/interface_analysis.hpp"
#include "fingering/imaging/history.hpp"
#include "fingering/particles/hdf5_snapshots.hpp"
#include "fingering/particles/snapshot_source.hpp"
#include "fingering/testing/input_error.hpp"

namespace fingering::phases {
namespace {
namespace fs = std::filesystem;

// Walls at x = 0 and L, two layers of 2 mm spheres in y; heavy (type 2) above
// z0 + a(t) cos(m pi x / L), light (type 1) below; a(t) = sqrt(p^2 + (A0 e^{n t})^2).
constexpr double kL = 0.1, kH = 0.06, kD = 0.002, kDepth = 0.004;
constexpr double kN = 1.5, kP = 1.5e-3, kOnset = 0.8, kZ0 = 0.03;
constexpr int kMode = 3, kSnapshots = 25;
constexpr double kInterval = 0.1;

particles::Snapshot bed(int index) {
  particles::Snapshot s;
  s.step = index * 10000;
  s.time_s = kInterval * index;
  s.time_known = true;
  s.box.hi = {kL, kDepth, kH};
  s.source = "bed " + std::to_string(index);
  const double a0 = kP * std::exp(-kN * kOnset);
  const double amp = std::hypot(kP, a0 * std::exp(kN * s.time_s));
  const double r = 0.5 * kD;  // touching the walls: the analysis region is the box itself
  std::int64_t id = 1;
  for (int i = 0; i < static_cast<int>(kL / kD + 0.5); ++i) {
    const double x = (i + 0.5) * kD;
    const double zi = kZ0 + amp * std::cos(kMode * std::numbers::pi * x / kL);
    for (int k = 0; k < static_cast<int>(kDepth / kD + 0.5); ++k) {
      for (int j = 0; j < static_cast<int>(kH / kD + 0.5); ++j) {
        const double z = (j + 0.5) * kD;
        const bool heavy = z > zi;
        s.id.push_back(id++);
        s.type.push_back(heavy ? 2 : 1);
        s.position_m.push_back({x, (k + 0.5) * kD, z});
        s.radius_m.push_back(r);
        s.mass_kg.push_back((heavy ? 6000.0 : 2500.0) * 4.0 / 3.0 * std::numbers::pi * r * r * r);
      }
    }
  }
  return s;
}

class RenderFrames : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fingering_frames_test_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    particles::Hdf5SnapshotWriter out(dir_ / "particles.h5");
    for (int i = 0; i < kSnapshots; ++i) out.write(bed(i));
    out.commit();
    options_.rule.heavy_types = {2};
    options_.rule.light_types = {1};
    options_.px_per_m = 4000;
  }
  void TearDown() override { fs::remove_all(dir_); }

  FrameRenderSummary render(const fs::path& folder, double slab_m = 0) {
    FrameRenderOptions o = options_;
    o.slab_depth_m = slab_m;
    auto source = particles::open_snapshots({dir_ / "particles.h5"});
    return render_frames(*source, folder, o);
  }

  fs::path dir_;
  FrameRenderOptions options_;
};

growth::AnalysisOptions analysis() {
  growth::AnalysisOptions a;
  a.max_k_per_m = 50;  // 0.05 per mm: the modes the bed's 2 mm grains resolve
  return a;
}

TEST_F(RenderFrames, ImagesOfTheFramesAgreeWithDumpsAndTheTruth) {
  const FrameRenderSummary s = render(dir_ / "frames");
  EXPECT_EQ(s.frames, static_cast<std::size_t>(kSnapshots));
  EXPECT_EQ(s.width_px, 400);
  EXPECT_EQ(s.height_px, 240);
  EXPECT_TRUE(s.uniform);
  EXPECT_NEAR(s.fps, 10.0, 1e-9);

  // The dump front end on the particles.
  dumps::Options d;
  d.snapshot.rule = options_.rule;
  d.snapshot.render_px_per_m = 4000;
  d.analysis = analysis();
  auto source = particles::open_snapshots({dir_ / "particles.h5"});
  const dumps::Analysis da = dumps::analyse(*source, d);

  // The image front end on the frames, timed by times.csv.
  imaging::TimeBase tb;
  tb.timestamps = dir_ / "frames" / "times.csv";
  imaging::FrameInput in = imaging::open_frames(dir_ / "frames", {}, tb);
  imaging::HistoryOptions ho;
  ho.extract.px_per_m = 4000;
  const imaging::ExtractedHistory ih = imaging::extract_history(in, ho);
  const growth::InterfaceAnalysis ia = growth::analyse_interfaces(ih.history, analysis());

  // The whole-depth frames hold dumps' phase image: the same z(x, t), column by column.
  ASSERT_EQ(ih.history.time_s, da.history.time_s);
  ASSERT_EQ(ih.history.x_m.size(), da.history.x_m.size());
  EXPECT_DOUBLE_EQ(ih.history.box_width_m, da.history.box_width_m);
  for (std::size_t i = 0; i < da.history.z_m.size(); ++i)
    ASSERT_NEAR(ih.history.z_m[i], da.history.z_m[i], 1e-12) << "sample " << i;

  const double k_true = kMode / (2 * kL);
  for (const auto* a : {&da.growth, &ia}) {
    const auto* kc = a->growth.kc();
    ASSERT_NE(kc, nullptr);
    EXPECT_NEAR(kc->k_per_m, k_true, 1e-9);
    EXPECT_GT(kc->n_stderr_per_s, 0);
    EXPECT_LE(std::abs(kc->n_per_s - kN), 2 * kc->n_stderr_per_s)
        << kc->n_per_s << " +- " << kc->n_stderr_per_s;
  }
  EXPECT_NEAR(ia.growth.kc()->n_per_s, da.growth.growth.kc()->n_per_s, 1e-12);
}

TEST_F(RenderFrames, FrontSlabSeesTheFrontLayerOnly) {
  // Move the back layer's heavy particles to light: seen from the front (one 2 mm layer) the
  // frames must not change; seen through the whole depth they do.
  const FrameRenderSummary s = render(dir_ / "front", 0.002);
  EXPECT_DOUBLE_EQ(s.slab_depth_m, 0.002);
  particles::Snapshot b = bed(kSnapshots - 1);
  const auto heavy = classify(b, options_.rule);
  auto mixed = heavy;
  for (std::size_t i = 0; i < b.size(); ++i)
    if (b.position_m[i].y() > 0.002) mixed[i] = 0;
  FrameRenderOptions o = options_;
  o.slab_depth_m = 0.002;
  const particles::Box region = analysis_region(b);
  const cv::Mat a = camera_frame(b, heavy, region, o), c = camera_frame(b, mixed, region, o);
  EXPECT_EQ(cv::countNonZero(a != c), 0);
  o.slab_depth_m = 0;
  EXPECT_GT(
      cv::countNonZero(camera_frame(b, heavy, region, o) != camera_frame(b, mixed, region, o)), 0);
}

TEST_F(RenderFrames, BadInputLeavesNothing) {
  fs::create_directories(dir_ / "busy");
  std::ofstream(dir_ / "busy" / "x.txt") << "mine";
  options_.names.out = "--out";
  options_.names.force = "--force";
  EXPECT_INPUT_ERROR(
      render(dir_ / "busy"),
      "--out " + (dir_ / "busy").string() + ": folder is not empty (--force writes into it)");
  EXPECT_INPUT_ERROR(render(dir_ / "deep", 0.01),
                     "slab depth: 0.01 m is deeper than the bed (0.004 m from " +
                         (dir_ / "particles.h5").string() + ":/snapshots/000000)");
  options_.rule.light_types = {3};
  EXPECT_THROW(render(dir_ / "typo"), InputError);
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir_))
    entries += e.path().filename() != "busy" && e.path().filename() != "particles.h5";
  EXPECT_EQ(entries, 0u) << "a staging folder or a target was left behind";
}

}  // namespace
}  // namespace fingering::phases
