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
#include "fingering/dem/gas_coupling.hpp"
#include "fingering/dem/run.hpp"
#include "fingering/particles/hdf5_snapshots.hpp"

namespace fingering::dem {
namespace {

namespace fs = std::filesystem;

// A bed of the paper's light particles, 10 mm deep, periodic in x (15 mm, 6 cells of 2.5 mm)
// between front and back walls 10 mm apart (4 cells), no vibration. The walls are frictionless
// so that they carry none of the bed (no Janssen support in so narrow a column): the test is of
// the momentum exchange, whose ideal is pressure drop = buoyant weight per area.
Config fluid_bed_config() {
  Config c;
  c.container_width_m = 0.015;
  c.container_depth_m = 0.01;
  c.container_height_m = 0.08;
  c.container_periodic_x = true;
  c.vibration_amplitude_m = 0.0;
  c.wall_friction = 0.0;
  c.light.layer_height_m = 0.01;
  c.heavy.layer_height_m = 0.0;
  c.insertion_settle_time_s = 0.08;
  c.gas_enabled = true;
  c.gas_cell_size_m = 2.5e-3;
  return c;
}

struct SweepPoint {
  double u = 0.0;
  double pressure_drop_pa = 0.0;  ///< mean over the averaging window
  double momentum_rate_pa = 0.0;  ///< change of the bed's z momentum over the window / area
  double bottom_pa = 0.0;         ///< mean force of the bed on the distributor (bottom wall) / area
};

// Sweeps U over `sweep` (two fixed-bed points, then fluidised ones; the third is checked against
// the weight) for a bed of the layer species of `c`.
void fluidisation_sweep(const Config& c, const std::vector<double>& sweep) {
  const double dt = c.dt_s;
  Engine e = prepare_poured(c, dt, true);
  const ParticleState& s = e.state();
  const double area = c.container_width_m * c.container_depth_m;
  double buoyant_weight = 0.0, solid_volume = 0.0, top = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double v = 4.0 / 3.0 * std::numbers::pi * std::pow(s.radius[i], 3);
    solid_volume += v;
    buoyant_weight += (s.mass[i] - c.gas_density_kg_per_m3 * v) * c.gravity_m_per_s2;
    top = std::max(top, s.z[i] + s.radius[i]);
  }
  const double weight_per_area = buoyant_weight / area;
  const double bed_eps = 1.0 - solid_volume / (area * top);

  GasCoupling gas(c, dt);
  const gas::Grid& g = gas.grid();
  // Two fixed-bed points, two fluidised ones (U_mf of these particles ~ 1 m/s). A fluidised bed
  // bubbles, so its pressure drop swings by tens of percent; the mean over a window equals the
  // weight up to the change of the bed's momentum over the window (Newton for the bed, walls
  // frictionless), which is subtracted.
  std::vector<SweepPoint> points;
  double bed_eps_gas = 0.0;
  auto bed_momentum = [&] {
    double p = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) p += s.mass[i] * s.vz[i];
    return p;
  };
  for (double u : sweep) {
    gas.set_inlet_velocity(u);
    const bool fluidised = u > 1.0;
    const std::int64_t hold = std::llround((fluidised ? 0.12 : 0.03) / dt);
    const std::int64_t from = fluidised ? std::llround(0.02 / dt) : hold / 2;
    SweepPoint pt{u, 0.0};
    int samples = 0;
    double p_start = 0.0;
    for (std::int64_t k = 0; k < hold; ++k) {
      if (k == from) p_start = bed_momentum();
      const bool sample = gas.due(e) && k >= from;
      if (gas.due(e)) {
        gas.exchange(e);
        if (sample) {
          // Inlet pressure: the two lowest cell layers extrapolated to z = 0.
          const gas::CellField& p = gas.solver()->pressure_pa();
          double p0 = 0.0, p1 = 0.0;
          for (int j = 0; j < g.n[1]; ++j)
            for (int i = 0; i < g.n[0]; ++i) {
              p0 += p[Eigen::Index(g.cell(i, j, 0))];
              p1 += p[Eigen::Index(g.cell(i, j, 1))];
            }
          p0 /= g.n[0] * g.n[1];
          p1 /= g.n[0] * g.n[1];
          const double p_inlet = 1.5 * p0 - 0.5 * p1;
          // Less the gas's own hydrostatic column.
          pt.pressure_drop_pa +=
              p_inlet - c.gas_outlet_pressure_pa -
              c.gas_density_kg_per_m3 * c.gravity_m_per_s2 * c.container_height_m;
          ++samples;
        }
      }
      e.step(sample);
      if (sample) pt.bottom_pa -= e.diagnostics().wall_force[4][2] / area;
    }
    pt.pressure_drop_pa /= samples;
    pt.bottom_pa /= samples;
    const double window = static_cast<double>(hold - from) * dt;
    pt.momentum_rate_pa = (bed_momentum() - p_start) / window / area;
    if (u == sweep[0]) {
      // The fixed bed's void fraction from the gas grid: cells between 2.5 and 7.5 mm.
      const gas::CellField& eps = gas.solver()->void_fraction();
      int count = 0;
      for (int k = 1; k < 3; ++k)
        for (int j = 0; j < g.n[1]; ++j)
          for (int i = 0; i < g.n[0]; ++i, ++count)
            bed_eps_gas += eps[Eigen::Index(g.cell(i, j, k))];
      bed_eps_gas /= count;
    }
    points.push_back(pt);
  }
  // U_mf: the fixed-bed branch dp = a U + b U^2 through the two fixed points meets the weight.
  const double u1 = points[0].u, u2 = points[1].u;
  const double d1 = points[0].pressure_drop_pa, d2 = points[1].pressure_drop_pa;
  const double b = (d2 / u2 - d1 / u1) / (u2 - u1), a = d1 / u1 - b * u1;
  const double u_mf = (-a + std::sqrt(a * a + 4 * b * weight_per_area)) / (2 * b);
  const double u_mf_kh = coupling::minimum_fluidisation_velocity(c.light.diameter_m,
                                                                 c.light.density_kg_per_m3,
                                                                 bed_eps_gas,
                                                                 c.gas_density_kg_per_m3,
                                                                 c.gas_viscosity_pa_s,
                                                                 c.gravity_m_per_s2);
  const double u_mf_kh04 = coupling::minimum_fluidisation_velocity(c.light.diameter_m,
                                                                   c.light.density_kg_per_m3,
                                                                   0.4,
                                                                   c.gas_density_kg_per_m3,
                                                                   c.gas_viscosity_pa_s,
                                                                   c.gravity_m_per_s2);
  const double u_mf_wy = coupling::wen_yu_minimum_fluidisation_velocity(c.light.diameter_m,
                                                                        c.light.density_kg_per_m3,
                                                                        c.gas_density_kg_per_m3,
                                                                        c.gas_viscosity_pa_s,
                                                                        c.gravity_m_per_s2);
  std::printf(
      "bed: %zu particles, eps %.3f (top), %.3f (gas cells 2.5-7.5 mm), weight/area %.2f Pa\n",
      s.size(),
      bed_eps,
      bed_eps_gas,
      weight_per_area);
  for (const SweepPoint& pt : points)
    std::printf(
        "U = %.2f m/s: dp = %.2f Pa = %.4f x weight/area; distributor carries %.4f; bed "
        "momentum rate %.4f; (dp + distributor - rate) / weight %.4f\n",
        pt.u,
        pt.pressure_drop_pa,
        pt.pressure_drop_pa / weight_per_area,
        pt.bottom_pa / weight_per_area,
        pt.momentum_rate_pa / weight_per_area,
        (pt.pressure_drop_pa + pt.bottom_pa - pt.momentum_rate_pa) / weight_per_area);
  std::printf(
      "U_mf: %.3f m/s from the sweep; Koch-Hill at eps %.3f: %.3f (at 0.4: %.3f); "
      "Wen-Yu: %.3f\n",
      u_mf,
      bed_eps_gas,
      u_mf_kh,
      u_mf_kh04,
      u_mf_wy);
  // Fixed bed: below the weight and rising with U.
  EXPECT_LT(points[0].pressure_drop_pa, 0.6 * weight_per_area);
  EXPECT_GT(points[1].pressure_drop_pa, 1.5 * points[0].pressure_drop_pa);
  // Just above U_mf the bed floats: pressure drop = weight per area within 5 %.
  EXPECT_NEAR(points[2].pressure_drop_pa / weight_per_area, 1.0, 0.05);
  // Further up this shallow bed bubbles and rains particles onto the distributor, which then
  // carries part of it; the balance pressure drop + distributor - momentum change = weight holds
  // at every point (the coupling's momentum exchange is consistent), within 5 %.
  for (const SweepPoint& pt : points)
    EXPECT_NEAR(
        (pt.pressure_drop_pa + pt.bottom_pa - pt.momentum_rate_pa) / weight_per_area, 1.0, 0.05)
        << "U = " << pt.u;
  // The sweep's U_mf near the drag law's for the bed's void fraction on the grid.
  EXPECT_NEAR(u_mf / u_mf_kh, 1.0, 0.25);
}

TEST(GasRun, FluidisationPressureDropLevelsAtTheBedsWeight) {
  fluidisation_sweep(fluid_bed_config(), {0.3, 0.6, 1.3, 1.6});
}

// The paper's heavy particles in the same column (3 x as many: 7 s here, so not in the default
// run; --gtest_also_run_disabled_tests). U_mf (Koch-Hill) ~ 1.2 m/s.
TEST(GasRun, DISABLED_FluidisationOfTheHeavySpecies) {
  Config c = fluid_bed_config();
  c.light.diameter_m = c.heavy.diameter_m;
  c.light.density_kg_per_m3 = c.heavy.density_kg_per_m3;
  fluidisation_sweep(c, {0.3, 0.6, 1.5, 1.8});
}

TEST(GasRun, DisabledGasLeavesTheDemRunBitIdentical) {
  Config c;
  c.container_width_m = 0.012;
  c.container_depth_m = 0.005;
  c.container_height_m = 0.04;
  c.light.layer_height_m = 0.003;
  c.heavy.layer_height_m = 0.003;
  c.insertion_settle_time_s = 0.02;
  c.duration_s = 0.01;
  c.snapshot_interval_s = 0.01;
  c.checkpoint_interval_s = 0.01;
  c.gas_enabled = false;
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
  Engine e = prepare_poured(c, c.dt_s, true);
  const std::int64_t total = std::llround(c.duration_s / c.dt_s);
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
}  // namespace fingering::dem
