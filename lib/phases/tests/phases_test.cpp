#include "fingering/phases/phases.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "fingering/core/error.hpp"
#include "fingering/imaging/interface.hpp"
#include "fingering/testing/input_error.hpp"

namespace fingering::phases {
namespace {

constexpr double kPi = std::numbers::pi;

// A bed 0.1 m wide, 0.006 m thick, 0.08 m high: light spheres (r 0.85 mm, type 1) below
// h(x) = 0.04 + 0.006 cos(2 pi 2 x / L), heavy spheres (r 0.58 mm, type 2) above, up to 0.07 m,
// on jittered lattices. Returns the truth h(x).
particles::Snapshot layered_bed(double (*h)(double)) {
  particles::Snapshot s;
  s.source = "constructed:1";
  s.box.lo = {0, 0, 0};
  s.box.hi = {0.1, 0.006, 0.08};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-0.1, 0.1);
  std::int64_t id = 1;
  auto fill = [&](double r, int type, bool below) {
    const double d = 2 * r;
    for (double x = r; x < 0.1 - r; x += d) {
      for (double y = r; y < 0.006 - r + 1e-12; y += d) {
        for (double z = r; z < 0.07; z += d) {
          const double px = x + jitter(rng) * r, pz = z + jitter(rng) * r;
          if ((pz < h(px)) != below) continue;
          s.id.push_back(id++);
          s.type.push_back(type);
          s.position_m.push_back({px, y, pz});
          s.radius_m.push_back(r);
          s.mass_kg.push_back((type == 2 ? 6000.0 : 2500.0) * 4.0 / 3.0 * kPi * r * r * r);
        }
      }
    }
  };
  fill(0.00085, 1, true);
  fill(0.00058, 2, false);
  return s;
}

double wavy(double x) { return 0.04 + 0.006 * std::cos(2 * kPi * 2 * x / 0.1); }

TEST(Phases, ClassifyByTypeRadiusAndDensity) {
  const auto s = layered_bed(wavy);
  const auto by_type = classify(s, {.heavy_types = {2}, .light_types = {1}});
  const auto by_radius =
      classify(s, {.heavy_types = {}, .light_types = {}, .radius_threshold_m = 0.0007});
  const auto by_density = classify(s,
                                   {.heavy_types = {},
                                    .light_types = {},
                                    .radius_threshold_m = 0,
                                    .density_threshold_kg_m3 = 4000});
  EXPECT_EQ(by_type, by_radius);
  EXPECT_EQ(by_type, by_density);
  std::size_t heavy = 0;
  for (auto v : by_type) heavy += v;
  EXPECT_GT(heavy, 100u);
  EXPECT_LT(heavy, s.size());
  // Type 1 in neither list:
  EXPECT_INPUT_ERROR(classify(s, {.heavy_types = {2}, .light_types = {}}),
                     "constructed:1: particle id 1 has type 1, in neither heavy types nor light "
                     "types");
  EXPECT_INPUT_ERROR(classify(s, {}),
                     "heavy types/light types: required (or radius threshold or density "
                     "threshold) to tell heavy from light particles");
  EXPECT_INPUT_ERROR(
      classify(s, {.heavy_types = {2}, .light_types = {1}, .radius_threshold_m = 1}),
      "phases: give exactly one of heavy types/light types, radius threshold or density threshold");
  try {
    classify(s, {.heavy_types = {2}, .light_types = {3}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has type 1"), std::string::npos) << e.what();
  }
}

TEST(Phases, RenderedSlabGivesTheConstructedInterface) {
  const auto s = layered_bed(wavy);
  const auto heavy = classify(s, {.heavy_types = {2}, .light_types = {1}});
  RenderOptions ro;
  ro.px_per_m = 4000;  // 4 px/mm
  const cv::Mat mask = render_heavy_mask(s, heavy, ro);
  ASSERT_EQ(mask.cols, 400);
  ASSERT_EQ(mask.rows, 320);
  imaging::ExtractOptions eo;
  eo.px_per_m = ro.px_per_m;
  eo.wall_px = 0;
  const auto f = imaging::interface_from_mask(mask, eo);
  if (std::getenv("FINGERING_DEBUG_PNG")) cv::imwrite("/tmp/phases_mask.png", mask);
  ASSERT_EQ(f.z_m.size(), 400u);
  // The lattice leaves the last ~1 mm next to the right wall empty: those columns have no
  // interface and are flagged, not guessed.
  EXPECT_GE(f.valid_columns, 390u);
  double err2 = 0;
  for (std::size_t i = 0; i < f.z_m.size(); ++i) {
    if (!f.valid(i)) continue;
    const double e = f.z_m[i] - wavy(f.x_m[i]);
    err2 += e * e;
  }
  // Within about one heavy grain diameter (1.16 mm) rms.
  EXPECT_LT(std::sqrt(err2 / static_cast<double>(f.valid_columns)), 0.0012);
  const cv::Mat grey = render_grey(s, heavy, ro);
  EXPECT_EQ(grey.at<std::uint8_t>(319, 200), 50);  // bottom: light
  EXPECT_EQ(grey.at<std::uint8_t>(60, 200), 200);  // z = 0.065: heavy
}

TEST(Phases, ParticleInterfaceFollowsTheHeavyFractionCrossing) {
  const auto s = layered_bed(wavy);
  const auto heavy = classify(s, {.heavy_types = {2}, .light_types = {1}});
  const auto pi = particle_interface(s, heavy, 0.0025, 0.0015, 0, 0.1, 0, 0.08);
  ASSERT_EQ(pi.x_m.size(), 40u);
  double err2 = 0;
  for (std::size_t i = 0; i < pi.x_m.size(); ++i) {
    ASSERT_TRUE(pi.valid[i]);
    const double e = pi.z_m[i] - wavy(pi.x_m[i]);
    err2 += e * e;
  }
  EXPECT_LT(std::sqrt(err2 / 40), 0.0015);
}

}  // namespace
}  // namespace fingering::phases
