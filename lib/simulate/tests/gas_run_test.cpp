// The DEM engine coupled to the gas (GasCoupling, docs/gas.md "Coupling in the run"):
// fluidisation of a settled bed of one species with the inlet velocity swept up, and a run with
// gas.enabled = false that must be bit-identical to the plain DEM loop.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <vector>

#include "fingering/coupling/drag.hpp"
#include "fingering/particles/hdf5_snapshots.hpp"
#include "fingering/simulate/fluidisation.hpp"
#include "fingering/simulate/gas_coupling.hpp"
#include "fingering/simulate/initial.hpp"
#include "fingering/simulate/run.hpp"

namespace fingering::simulate {
namespace {

namespace fs = std::filesystem;
using dem::Engine;
using dem::ParticleState;

// The fluidisation column (fluidisation_column(): the paper's light particles, 10 mm deep,
// periodic in x, frictionless front and back walls, 2.5 mm cells, no vibration), U swept over
// two fixed-bed points and two fluidised ones. The test is of the momentum exchange, whose ideal
// is pressure drop = buoyant weight per area.
void check_fluidisation(const Config& c, const std::vector<double>& sweep) {
  FluidisationOptions o;
  o.velocities_m_per_s = sweep;
  const FluidisationCurve r = fluidisation_curve(c, o);
  const double W = r.weight_per_area_pa;
  std::printf(
      "bed: %zu particles, eps %.3f (top), %.3f (gas cells inside the bed), weight/area %.2f Pa\n",
      r.particles,
      r.bed_void_fraction_top,
      r.bed_void_fraction_grid,
      W);
  for (const FluidisationPoint& pt : r.points)
    std::printf(
        "U = %.2f m/s (%s): dp = %.2f Pa = %.4f x weight/area; distributor carries %.4f; bed "
        "momentum rate %.4f; (dp + distributor - rate) / weight %.4f\n",
        pt.u_m_per_s,
        pt.fixed_bed ? "fixed" : "fluidised",
        pt.pressure_drop_pa,
        pt.pressure_drop_pa / W,
        pt.distributor_pa / W,
        pt.momentum_rate_pa / W,
        (pt.pressure_drop_pa + pt.distributor_pa - pt.momentum_rate_pa) / W);
  std::printf(
      "U_mf: %.3f m/s from the sweep; Koch-Hill at eps %.3f: %.3f (at 0.4: %.3f); "
      "Wen-Yu: %.3f\n",
      r.u_mf_sweep_m_per_s,
      r.bed_void_fraction_grid,
      r.u_mf_koch_hill_m_per_s,
      r.u_mf_koch_hill_04_m_per_s,
      r.u_mf_wen_yu_m_per_s);
  ASSERT_EQ(r.points.size(), 4u);
  EXPECT_TRUE(r.points[0].fixed_bed && r.points[1].fixed_bed);
  EXPECT_FALSE(r.points[2].fixed_bed || r.points[3].fixed_bed);
  // Fixed bed: below the weight and rising with U.
  EXPECT_LT(r.points[0].pressure_drop_pa, 0.6 * W);
  EXPECT_GT(r.points[1].pressure_drop_pa, 1.5 * r.points[0].pressure_drop_pa);
  // Just above U_mf the bed floats: pressure drop = weight per area within 5 %.
  EXPECT_NEAR(r.points[2].pressure_drop_pa / W, 1.0, 0.05);
  // Further up this shallow bed bubbles and rains particles onto the distributor, which then
  // carries part of it; the balance pressure drop + distributor - momentum change = weight holds
  // at every point (the coupling's momentum exchange is consistent), within 5 %.
  for (const FluidisationPoint& pt : r.points)
    EXPECT_NEAR((pt.pressure_drop_pa + pt.distributor_pa - pt.momentum_rate_pa) / W, 1.0, 0.05)
        << "U = " << pt.u_m_per_s;
  // The sweep's U_mf near the drag law's for the bed's void fraction on the grid.
  EXPECT_NEAR(r.u_mf_sweep_m_per_s / r.u_mf_koch_hill_m_per_s, 1.0, 0.25);
  // And, independently, the fixed-bed branch through the two fixed points by hand.
  const double u1 = r.points[0].u_m_per_s, u2 = r.points[1].u_m_per_s;
  const double d1 = r.points[0].pressure_drop_pa, d2 = r.points[1].pressure_drop_pa;
  const double b = (d2 / u2 - d1 / u1) / (u2 - u1), a = d1 / u1 - b * u1;
  EXPECT_NEAR(r.u_mf_sweep_m_per_s, (-a + std::sqrt(a * a + 4 * b * W)) / (2 * b), 1e-9);
}

TEST(GasRun, FluidisationPressureDropLevelsAtTheBedsWeight) {
  check_fluidisation(fluidisation_column(), {0.3, 0.6, 1.3, 1.6});
}

// The paper's heavy particles in the same column (3 x as many: 7 s here, so not in the default
// run; --gtest_also_run_disabled_tests). U_mf (Koch-Hill) ~ 1.2 m/s.
TEST(GasRun, DISABLED_FluidisationOfTheHeavySpecies) {
  check_fluidisation(single_species(fluidisation_column(), Species::kHeavy), {0.3, 0.6, 1.5, 1.8});
}

TEST(GasRun, DisabledGasLeavesTheDemRunBitIdentical) {
  Config c;
  c.container.width = 0.012;
  c.container.depth = 0.005;
  c.container.height = 0.04;
  c.light.layer_height_m = 0.003;
  c.heavy.layer_height_m = 0.003;
  c.insertion.settle_time_s = 0.02;
  c.run.duration_s = 0.01;
  c.run.snapshot_interval_s = 0.01;
  c.run.checkpoint_interval_s = 0.01;
  c.gas.enabled = false;
  const fs::path dir = fs::temp_directory_path() / "fingering_gas_off_test";
  fs::remove_all(dir);
  RunOptions opt;
  opt.out_dir = dir;
  opt.quiet = true;
  run_fresh(c, opt);
  particles::Hdf5SnapshotReader in(dir / "particles.h5");
  ASSERT_EQ(in.size(), 2u);
  const particles::Snapshot last = in.read(1);
  EXPECT_FALSE(in.has_gas(1));
  // The plain DEM loop, no GasCoupling anywhere.
  Engine e = prepare_poured(c, c.run.dt_s, true);
  const std::int64_t total = std::llround(c.run.duration_s / c.run.dt_s);
  while (e.step_count() < total) e.step(e.step_count() + 1 == total);
  const ParticleState& s = e.state();
  ASSERT_EQ(last.size(), s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    ASSERT_EQ(last.position_m[i].x(), s.x[i]);
    ASSERT_EQ(last.position_m[i].y(), s.y[i]);
    ASSERT_EQ(last.position_m[i].z(), s.z[i]);
    ASSERT_EQ(last.velocity_m_per_s[i].z(), s.vz[i]);
    ASSERT_EQ(last.force_n[i].z(), s.fz[i]);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fingering::simulate
