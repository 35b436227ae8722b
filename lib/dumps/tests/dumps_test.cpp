// The dump front end's analysis fed from memory, as the generator will feed it: a constructed
// heavy-over-light bed whose interface carries one growing wall mode of known rate.
#include "fingering/dumps/dumps.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fingering/testing/input_error.hpp"

namespace fingering::dumps {
namespace {

// Particles on a lattice in a 120 x 6 x 60 mm box; those above z = h0 + A(t) cos(2 pi x / L)
// are heavy (type 2), the others light (type 1). One layer in y.
particles::Frame bed(std::int64_t step, double t, double amplitude_m) {
  particles::Frame f;
  auto& s = f.snapshot;
  s.step = step;
  s.time_s = t;
  s.time_known = true;
  s.box.lo = Eigen::Vector3d(0, 0, 0);
  s.box.hi = Eigen::Vector3d(0.12, 0.006, 0.06);
  const double r = 0.75e-3, d = 2 * r, L = 0.12;
  std::int64_t id = 1;
  for (double x = r; x < 0.12; x += d) {
    // Plus a deterministic jitter of +-1 mm per column and snapshot: the noise plateau a real
    // bed has (a flat lattice would give modes of exactly zero amplitude).
    std::uint64_t hash = (static_cast<std::uint64_t>(id) * 6364136223846793005ULL) ^
                         (static_cast<std::uint64_t>(step) * 1442695040888963407ULL);
    hash ^= hash >> 29;
    hash *= 0xbf58476d1ce4e5b9ULL;
    hash ^= hash >> 32;
    const double jitter = 1e-3 * (static_cast<double>(hash % 2001) / 1000.0 - 1.0);
    const double h = 0.03 + amplitude_m * std::cos(2 * std::numbers::pi * x / (L / 2)) + jitter;
    for (double z = r; z < 0.06; z += d) {
      s.id.push_back(id++);
      s.type.push_back(z > h ? 2 : 1);
      s.position_m.emplace_back(x, 0.003, z);
      s.radius_m.push_back(r);
      const double rho = z > h ? 6000.0 : 2500.0;
      s.mass_kg.push_back(rho * 4.0 / 3.0 * std::numbers::pi * r * r * r);
    }
  }
  s.columns = {"id", "type", "x", "y", "z", "radius", "mass"};
  particles::check_frame(f);
  return f;
}

class MemorySource final : public particles::SnapshotSource {
 public:
  explicit MemorySource(std::vector<particles::Frame> frames) : frames_(std::move(frames)) {}
  bool next(particles::Frame& f) override {
    if (i_ == frames_.size()) return false;
    f = frames_[i_++];
    return true;
  }
  std::vector<std::string> inputs() const override { return {"memory"}; }

 private:
  std::vector<particles::Frame> frames_;
  std::size_t i_ = 0;
};

Options options() {
  Options o;
  o.snapshot.rule.heavy_types = {2};
  o.snapshot.rule.light_types = {1};
  o.snapshot.render_px_per_m = 4000;
  o.snapshot.wall_px = 0;
  o.snapshot.keep_render = true;
  o.analysis.max_k_per_m = 60;  // the modes a 120 mm bed resolves well (m <= 7)
  return o;
}

TEST(DumpsAnalysis, FindsTheGrowingModeFromAnInMemorySource) {
  // A(t) = 0.3 mm exp(1.2 t) for 3 s, below the lattice's 1.5 mm steps at first (the noise
  // plateau), 9.7 mm at the end: n = 1.2 1/s at k = 2 / L.
  std::vector<particles::Frame> frames;
  for (int i = 0; i < 30; ++i) {
    const double t = 0.1 * i;
    frames.push_back(bed(1000 * i, t, 0.3e-3 * std::exp(1.2 * t)));
  }
  // Out of time order, as shells sort dump.10000 before dump.2000.
  std::swap(frames[3], frames[7]);
  MemorySource source(std::move(frames));
  const Analysis a = analyse(source, options());
  ASSERT_EQ(a.snapshots.size(), 30u);
  for (std::size_t i = 1; i < a.snapshots.size(); ++i) {
    EXPECT_GT(a.snapshots[i].time_s, a.snapshots[i - 1].time_s);
  }
  ASSERT_NE(a.growth.growth.kc(), nullptr);
  EXPECT_NEAR(a.growth.growth.kc()->k_per_m, 2.0 / 0.12, 1e-6);
  EXPECT_NEAR(a.growth.growth.kc()->n_per_s, 1.2, 0.12);
  // Only the first, middle and last renders are kept.
  EXPECT_EQ(a.kept_renders, (std::vector<std::size_t>{0, 15, 29}));
  for (std::size_t i = 0; i < a.snapshots.size(); ++i) {
    const bool kept = i == 0 || i == 15 || i == 29;
    EXPECT_EQ(!a.snapshots[i].grey.empty(), kept) << i;
  }
  // No contacts anywhere: no Y, and the reason says so.
  EXPECT_FALSE(a.yield.available);
  EXPECT_EQ(a.yield.note,
            "no contact forces for any snapshot: no contact stress, no yield parameter");
  EXPECT_TRUE(std::isnan(a.pressure_interface_pa[0]));
  // A lattice bed is closely packed in x-z: phi of one layer of spheres in a 6 mm slab.
  EXPECT_GT(a.solid_fraction_mean, 0.0);
}

TEST(DumpsAnalysis, RejectsRepeatedTimesAndTooFewSnapshots) {
  {
    MemorySource one({bed(0, 0.0, 1e-3)});
    EXPECT_INPUT_ERROR(analyse(one, options()),
                       "dumps: 1 snapshot(s); the growth analysis needs a time series");
  }
  auto a = bed(0, 0.0, 1e-3);
  auto b = bed(0, 0.0, 1e-3);
  a.snapshot.source = "a:1";
  b.snapshot.source = "b:1";
  MemorySource twice({a, b});
  EXPECT_INPUT_ERROR(analyse(twice, options()),
                     "b:1: snapshot time 0 s repeats an earlier one (give the time step, "
                     "or one copy of each step)");
}

TEST(DumpsGas, VoidMapIsTheMeanOverY) {
  // 3 x 2 x 2 cells, value 100 k + 10 j + i: the y mean of column (i, k) is 100 k + 5 + i.
  particles::GasFields g;
  g.cells = {3, 2, 2};
  g.origin_m = Eigen::Vector3d(0.01, 0, -0.001);
  g.spacing_m = Eigen::Vector3d(0.005, 0.005, 0.004);
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 3; ++i) g.void_fraction.push_back(100.0 * k + 10.0 * j + i);
  const GasVoidMap m = gas_void_map(g, "snap");
  ASSERT_EQ(m.nx, 3);
  ASSERT_EQ(m.nz, 2);
  EXPECT_EQ(m.x0_m, 0.01);
  EXPECT_EQ(m.z0_m, -0.001);
  EXPECT_EQ(m.dz_m, 0.004);
  const std::vector<double> want = {5, 6, 7, 105, 106, 107};
  EXPECT_EQ(m.void_fraction, want);
  EXPECT_TRUE(gas_void_map(particles::GasFields{}, "snap").empty());
  g.void_fraction.pop_back();
  EXPECT_INPUT_ERROR(gas_void_map(g, "snap"),
                     "snap: gas void fraction has 11 values; expected nx*ny*nz = 3*2*2");
}

TEST(DumpsGas, FramesWithAndWithoutGasAreNotMixed) {
  // A coupled run's snapshot beside a DEM-only one: two runs mixed.
  particles::Frame a = bed(0, 0.0, 1e-4), b = bed(1000, 0.1, 2e-4);
  a.snapshot.source = "a:1";
  b.snapshot.source = "b:1";
  a.gas.cells = {1, 1, 1};
  a.gas.spacing_m = Eigen::Vector3d(0.12, 0.006, 0.06);
  a.gas.void_fraction = {0.5};
  MemorySource src({a, b});
  EXPECT_INPUT_ERROR(analyse(src, options()),
                     "b:1: has no gas unlike a:1; analyse one run at a time");
}

}  // namespace
}  // namespace fingering::dumps

namespace fingering::dumps {
namespace {

// The image front end's rule applies to the rendered slab, chosen as in `fingering images`: a
// light pocket (3 x 3 grains) inside the heavy layer ends the paper's column scan there, while
// the robust rule (the default) sees through it to the interface below.
TEST(DumpsSnapshot, TakesTheImageRuleItIsGiven) {
  particles::Frame f = bed(0, 0.0, 0.0);
  auto& s = f.snapshot;
  const double r = 0.75e-3;
  int pocket = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Eigen::Vector3d& p = s.position_m[i];
    if (p.x() > 30e-3 && p.x() < 34.5e-3 && p.z() > 44e-3 && p.z() < 48.5e-3) {
      s.type[i] = 1;
      s.mass_kg[i] = 2500.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
      ++pocket;
    }
  }
  ASSERT_EQ(pocket, 9);
  particles::check_frame(f);
  SnapshotOptions o = options().snapshot;
  EXPECT_EQ(o.interface_rule, imaging::InterfaceRule::kAttached);  // the images default
  const SnapshotAnalysis attached = analyse_snapshot(f, s.box, o);
  o.interface_rule = imaging::InterfaceRule::kColumn;
  const SnapshotAnalysis column = analyse_snapshot(f, s.box, o);
  ASSERT_EQ(attached.z_m.size(), column.z_m.size());
  int under_pocket = 0;
  for (std::size_t j = 0; j < attached.z_m.size(); ++j) {
    const double x = attached.x_m[j];
    ASSERT_TRUE(attached.valid[j] && column.valid[j]) << x;
    // The interface lies at 30 +- 1 mm (the jitter) plus up to a grain of rendering.
    EXPECT_NEAR(attached.z_m[j], 30e-3, 2.5e-3) << x;
    if (x > 30.5e-3 && x < 34e-3) {
      // The top edge of the pocket's highest grains (centres at 47.25 mm).
      EXPECT_NEAR(column.z_m[j], 48.0e-3, 0.5e-3) << x;
      ++under_pocket;
    } else if (x < 29e-3 || x > 35.5e-3) {
      EXPECT_EQ(column.z_m[j], attached.z_m[j]) << x;
    }
  }
  EXPECT_GT(under_pocket, 10);  // 4 px/mm over 3.5 mm
}

}  // namespace
}  // namespace fingering::dumps
