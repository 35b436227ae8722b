// The paper's defaults and the one-line errors for bad gas settings.
#include "fingering/gas/options.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "fingering/core/error.hpp"
#include "fingering/gas/grid.hpp"

namespace fingering::gas {
namespace {

const Eigen::Vector3d kPaperBox{0.2, 0.01, 0.2};

std::string error_of(const GasOptions& o,
                     double d_max = 1.7e-3 * 1.1,
                     double dt = 1e-5,
                     const Eigen::Vector3d& box = kPaperBox) {
  try {
    validate(o, box, d_max, dt);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(GasOptions, DefaultsAreThePapersAndValid) {
  const GasOptions o;
  EXPECT_EQ(o.inlet_velocity_m_per_s, 1.13);
  EXPECT_EQ(o.cell_size_m, 5e-3);
  EXPECT_EQ(o.density_kg_per_m3, 1.2);
  EXPECT_EQ(o.viscosity_pa_s, 1.8e-5);
  EXPECT_EQ(o.outlet_pressure_pa, 1.2e5);
  EXPECT_EQ(o.coupling_interval_s, 5e-4);
  EXPECT_EQ(error_of(o), "");
  const Grid g = make_grid(kPaperBox, o.cell_size_m, false);
  EXPECT_EQ(g.n[0], 40);
  EXPECT_EQ(g.n[1], 2);
  EXPECT_EQ(g.n[2], 40);
}

TEST(GasOptions, CellSizeMustDivideTheContainer) {
  GasOptions o;
  o.cell_size_m = 3e-3;  // 0.01 / 0.003 = 3.33
  const std::string e = error_of(o);
  EXPECT_NE(e.find("gas.cell_size_m = 0.003 m does not divide container.width_m = 0.2 m"),
            std::string::npos)
      << e;
  o.cell_size_m = -1.0;
  EXPECT_NE(error_of(o).find("gas.cell_size_m = -1: expected a finite cell size > 0 m"),
            std::string::npos);
  EXPECT_EQ(error_of(o).find('\n'), std::string::npos);
}

TEST(GasOptions, CellMustBeLargerThanTheLargestParticle) {
  GasOptions o;
  o.cell_size_m = 1e-3;
  const std::string e = error_of(o, 1.87e-3);
  EXPECT_NE(e.find("gas.cell_size_m = 0.001 m is smaller than the largest particle (0.00187 m)"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("unresolved"), std::string::npos);
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST(GasOptions, InletVelocityMustBeUpwardAndPlausible) {
  GasOptions o;
  o.inlet_velocity_m_per_s = -0.1;
  EXPECT_NE(error_of(o).find("gas.inlet_velocity_m_per_s = -0.1: expected an upward superficial "
                             "velocity in [0, 50] m/s"),
            std::string::npos);
  o.inlet_velocity_m_per_s = 1130.0;  // mm/s typed as m/s
  EXPECT_NE(error_of(o).find("gas.inlet_velocity_m_per_s = 1130"), std::string::npos);
  o.inlet_velocity_m_per_s = 0.0;  // gas off at the inlet is fine
  EXPECT_EQ(error_of(o), "");
}

TEST(GasOptions, CouplingIntervalMustBeAMultipleOfDt) {
  GasOptions o;
  o.coupling_interval_s = 5.5e-5;
  const std::string e = error_of(o, 1.87e-3, 1e-5);
  EXPECT_NE(e.find("gas.coupling_interval_s = 5.5e-05 s is not a whole multiple of dt_s = 1e-05 s"),
            std::string::npos)
      << e;
  o.coupling_interval_s = 5e-6;  // shorter than one DEM step
  EXPECT_NE(error_of(o, 1.87e-3, 1e-5).find("not a whole multiple"), std::string::npos);
  o.coupling_interval_s = 5e-4;  // 50 steps: 5e-4 / 1e-5 is 49.999999999999993 in doubles
  EXPECT_EQ(error_of(o, 1.87e-3, 1e-5), "");
}

TEST(GasOptions, PhysicalConstantsMustBePositive) {
  GasOptions o;
  o.density_kg_per_m3 = 0.0;
  EXPECT_NE(error_of(o).find("gas.density_kg_per_m3 = 0: expected a finite value > 0 kg/m^3"),
            std::string::npos);
  o = GasOptions{};
  o.viscosity_pa_s = -1e-5;
  EXPECT_NE(error_of(o).find("gas.viscosity_pa_s = -1e-05"), std::string::npos);
  o = GasOptions{};
  o.outlet_pressure_pa = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_of(o).find("gas.outlet_pressure_pa = nan"), std::string::npos);
}

// Positive but absurd: a density or viscosity of 1e300 passed and ended in assertions of the
// coupled run and the fluidisation curve (issue 23 #3, #12).
TEST(GasOptions, PhysicalConstantsAreBounded) {
  GasOptions o;
  o.density_kg_per_m3 = 1e300;
  EXPECT_NE(error_of(o).find("gas.density_kg_per_m3 = 1e+300: expected at most 10000 kg/m^3"),
            std::string::npos)
      << error_of(o);
  o = GasOptions{};
  o.viscosity_pa_s = 1e300;
  EXPECT_NE(error_of(o).find("gas.viscosity_pa_s = 1e+300: expected at most 1 Pa s"),
            std::string::npos);
  o = GasOptions{};
  o.outlet_pressure_pa = 1e300;
  EXPECT_NE(error_of(o).find("gas.outlet_pressure_pa = 1e+300: expected at most 1e+09 Pa"),
            std::string::npos);
  o = GasOptions{};  // 1 nm cells: 4e23 of them (the cast to int overflowed before)
  o.cell_size_m = 1e-9;
  EXPECT_NE(error_of(o, 1e-10).find("gas.cell_size_m = 1e-09 m: the gas grid of 4e+23 cells would "
                                    "need"),
            std::string::npos)
      << error_of(o, 1e-10);
  o = GasOptions{};  // water still passes
  o.density_kg_per_m3 = 1000.0;
  o.viscosity_pa_s = 1e-3;
  EXPECT_EQ(error_of(o), "");
}

}  // namespace
}  // namespace fingering::gas
