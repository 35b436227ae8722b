// insertion.friction: the layers poured and settled with another friction than the run's (the
// way to reach a set solid fraction), the run itself with its own friction from t = 0.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <numbers>
#include <vector>

#include "fingering/core/error.hpp"
#include "fingering/simulate/config.hpp"
#include "fingering/simulate/initial.hpp"
#include "fingering/simulate/liggghts_export.hpp"
#include "fingering/simulate/setup.hpp"
#include "tiny_run.hpp"

namespace fingering::simulate {
namespace {

namespace fs = std::filesystem;
using dem::Engine;

// One layer of ~1,100 heavy grains (1.16 mm) in a 30 x 5 mm box, poured 10 mm deep and settled
// 0.05 s: deep enough (~9 grains) that the packing's solid fraction is a bulk number.
Config heavy_bed(double settle_friction) {
  Config c = testing::tiny_run({"container.width_m=0.03",
                                "container.height_m=0.06",
                                "light.layer_height_m=0",
                                "heavy.layer_height_m=0.01",
                                "insertion.settle_time_s=0.05"});
  c.insertion.friction = settle_friction;
  return c;
}

// Solid fraction below the bed's surface: particle volume with centres in [2 mm, 6 mm] over that
// slab's volume (away from the floor's ordered first layer and the loose surface).
double bulk_solid_fraction(const Engine& e, const Config& c) {
  const auto& s = e.state();
  const double lo = c.container.z0 + 0.002, hi = c.container.z0 + 0.006;
  double v = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.z[i] >= lo && s.z[i] < hi)
      v += 4.0 / 3.0 * std::numbers::pi * s.radius[i] * s.radius[i] * s.radius[i];
  return v / (c.container.width * c.container.depth * (hi - lo));
}

TEST(SettleFriction, AFrictionlessPourPacksDenserAndTheRunKeepsItsOwnFriction) {
  const Config mu_run = heavy_bed(-1.0);  // poured and settled with contact.friction = 0.3
  const Config mu_0 = heavy_bed(0.0);
  const Engine a = prepare_poured(mu_run, mu_run.run.dt_s, true);
  const Engine b = prepare_poured(mu_0, mu_0.run.dt_s, true);
  ASSERT_EQ(a.state().size(), b.state().size());
  ASSERT_GT(a.state().size(), 800u);
  const double phi_a = bulk_solid_fraction(a, mu_run), phi_b = bulk_solid_fraction(b, mu_0);
  // Frictionless spheres settle towards random close packing (~0.64); with mu = 0.3 the pour
  // jams looser (~0.58 in the paper-scale copy, docs/paper-reproduction.md).
  EXPECT_GT(phi_b, phi_a + 0.02) << "mu_p 0.3 pour: " << phi_a << ", frictionless pour: " << phi_b;
  // Either way the run starts at t = 0 with the run's friction and the vibrated container.
  for (const Engine* e : {&a, &b}) {
    EXPECT_EQ(e->step_count(), 0);
    EXPECT_EQ(e->params().friction, mu_run.contact.friction);
    EXPECT_EQ(e->params().wall_friction, mu_run.wall.friction);
    EXPECT_EQ(e->params().container.amplitude, mu_run.container.amplitude);
  }
  // The settling itself ran with the setting.
  EXPECT_EQ(settling_params(mu_0, mu_0.run.dt_s).friction, 0.0);
  EXPECT_EQ(settling_params(mu_0, mu_0.run.dt_s).wall_friction, 0.0);
  EXPECT_EQ(settling_params(mu_run, mu_run.run.dt_s).friction, mu_run.contact.friction);
}

TEST(SettleFriction, ValuesBetweenMinusOneAndZeroAreRefused) {
  Config c = testing::tiny_run({"insertion.friction=-0.5"});
  try {
    validate(c);
    FAIL() << "insertion.friction = -0.5 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("insertion.friction"), std::string::npos) << e.what();
  }
  EXPECT_THROW(testing::tiny_run({"insertion.friction=-2"}), InputError);  // below the range
  c.insertion.friction = 0.1;
  EXPECT_NO_THROW(validate(c));
}

TEST(SettleFriction, TheExportRefusesAPourItCannotWrite) {
  const Config c = testing::tiny_run({"insertion.friction=0.1"});
  const fs::path dir = fs::temp_directory_path() / "fingering_settle_friction_export";
  fs::remove_all(dir);
  EXPECT_THROW(export_liggghts(c, dir, std::nullopt, false), InputError);
  EXPECT_FALSE(fs::exists(dir));
}

}  // namespace
}  // namespace fingering::simulate
