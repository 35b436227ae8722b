// The gas solver against flows with known solutions: plug flow through an empty column
// (hydrostatic pressure), plane Poiseuille flow (viscous stress and no-slip walls), Darcy flow
// through a layer of given drag coefficient, gas mass conservation with a void fraction that
// changes in time, and stability under drag far stiffer than the time step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "fingering/gas/grid.hpp"
#include "fingering/gas/solver.hpp"
#include "test_util.hpp"

namespace fingering::gas {
namespace {

constexpr double kG = 9.81;

TEST(GasFlow, EmptyColumnGivesPlugFlowAndHydrostaticPressure) {
  const Grid grid = make_grid({0.02, 0.005, 0.1}, 5e-3, false);  // 4 x 1 x 20 cells
  for (double eps : {1.0, 0.5}) {
    SolverOptions opt;
    opt.walls = WallType::kSlip;
    const CellField void_fraction = CellField::Constant(Eigen::Index(grid.cells()), eps);
    Solver solver(grid, opt, void_fraction);
    StepInput in;
    in.dt_s = 1e-3;
    in.void_fraction = &void_fraction;
    in.inlet_velocity_m_per_s = 1.13;
    in.body_acceleration_m_per_s2 = {0.0, 0.0, -kG};
    test::run_to_steady(solver, in, 1e-9, 500);
    // Interstitial velocity U / eps everywhere, no cross flow.
    EXPECT_NEAR((solver.face_velocity(2) - 1.13 / eps).abs().maxCoeff(), 0.0, 1e-9);
    EXPECT_NEAR(solver.face_velocity(0).abs().maxCoeff(), 0.0, 1e-9);
    EXPECT_NEAR(solver.face_velocity(1).abs().maxCoeff(), 0.0, 1e-9);
    // p = p_out + rho g (top - z): uniform flow has no viscous stress, so only hydrostatics.
    for (int k = 0; k < grid.n[2]; ++k) {
      const double z = grid.cell_centre(0, 0, k)[2];
      EXPECT_NEAR(test::layer_pressure(solver, k), 1.2e5 + 1.2 * kG * (0.1 - z), 1e-7)
          << "layer " << k;
    }
  }
}

TEST(GasFlow, VibratingContainerFrameFeelsTheFrameAcceleration) {
  // The grid moves with the container z_c = A sin(2 pi f t); in its frame the inlet blows U
  // relative to the container and the gas feels g - a_c. Incompressible plug flow adjusts at
  // once, so after each step dp/dz = rho (g_z - a_c(t)) everywhere, with w = U/eps unchanged.
  const Grid grid = make_grid({0.01, 0.005, 0.05}, 5e-3, false);
  SolverOptions opt;
  opt.walls = WallType::kSlip;
  const CellField eps = CellField::Constant(Eigen::Index(grid.cells()), 0.8);
  Solver solver(grid, opt, eps);
  StepInput in;
  in.dt_s = 5e-4;
  in.void_fraction = &eps;
  in.inlet_velocity_m_per_s = 1.13;
  const double A = 1e-3, f = 10.0, w = 2 * std::numbers::pi * f;
  for (int s = 1; s <= 200; ++s) {
    const double t = s * in.dt_s;
    const double a_c = -A * w * w * std::sin(w * t);
    in.body_acceleration_m_per_s2 = {0.0, 0.0, -kG - a_c};
    solver.step(in);
    if (s < 20) continue;
    const double dpdz =
        (test::layer_pressure(solver, 8) - test::layer_pressure(solver, 1)) / (7 * 5e-3);
    ASSERT_NEAR(dpdz, 1.2 * (-kG - a_c), 1e-6) << "t = " << t;
    ASSERT_NEAR(solver.face_velocity(2)[Eigen::Index(grid.face(2, 1, 0, 5))], 1.13 / 0.8, 1e-9);
  }
}

TEST(GasFlow, PlanePoiseuilleBetweenNoSlipWalls) {
  // Plates at y = 0 and y = D (front/back walls), periodic x, uniform inlet at the bottom. Far
  // from the inlet the flow is fully developed: w(y) = 1.5 U (1 - (2y/D - 1)^2) and
  // -dp/dz = 12 mu U / D^2 + rho g (Re = U D / nu = 0.02: developed within ~D).
  const double D = 0.012, h = 1e-3, U = 0.01, mu = 0.006, rho = 1.0;
  Grid grid;
  grid.n = {1, 12, 28};
  grid.spacing_m = {0.05, h, h};
  grid.periodic_x = true;
  SolverOptions opt;
  opt.density_kg_per_m3 = rho;
  opt.viscosity_pa_s = mu;
  opt.outlet_pressure_pa = 0.0;
  const CellField eps = CellField::Ones(Eigen::Index(grid.cells()));
  Solver solver(grid, opt, eps);
  StepInput in;
  in.void_fraction = &eps;
  in.inlet_velocity_m_per_s = U;
  in.body_acceleration_m_per_s2 = {0.0, 0.0, -kG};
  in.dt_s = solver.stable_dt_s(0.8);
  solver.set_hydrostatic_pressure(in.body_acceleration_m_per_s2);
  // 1.5 viscous times D^2 / nu: the slowest transient has decayed by exp(-1.5 pi^2) ~ 4e-7.
  const int steps = static_cast<int>(1.5 * D * D * rho / mu / in.dt_s);
  for (int s = 0; s < steps; ++s) solver.step(in);
  const double dpdz =
      (test::layer_pressure(solver, 24) - test::layer_pressure(solver, 14)) / (10 * h);
  // The viscous part alone (hydrostatics removed): 12 cells across the gap give it to ~1.5 %.
  const double viscous = -dpdz - rho * kG, expected = 12.0 * mu * U / (D * D);
  std::printf("Poiseuille: viscous -dp/dz %.5f Pa/m, expected %.5f Pa/m (ratio %.5f)\n",
              viscous,
              expected,
              viscous / expected);
  EXPECT_NEAR(viscous / expected, 1.0, 0.02);
  // The MAC wall ghost (u_ghost = -u_1, wall half a cell away) makes the exact discrete solution
  // the parabola plus G h^2 / (8 mu), hence -dp/dz = (12 mu U / D^2) / (1 + 1.5 h^2 / D^2):
  // second order, and checked more tightly (what remains is the developing entrance flow).
  EXPECT_NEAR(viscous / (expected / (1.0 + 1.5 * h * h / (D * D))), 1.0, 0.005);
  // Velocity profile at layer 20 against the parabola (2 % of the peak).
  for (int j = 0; j < grid.n[1]; ++j) {
    const double y = (j + 0.5) * h;
    const double w = solver.face_velocity(2)[Eigen::Index(grid.face(2, 0, j, 20))];
    const double exact = 1.5 * U * (1.0 - std::pow(2.0 * y / D - 1.0, 2));
    EXPECT_NEAR(w, exact, 0.02 * 1.5 * U) << "y = " << y;
  }
}

TEST(GasFlow, DarcyLayerPressureDropIsExact) {
  // A layer of cells with eps = 0.4 and drag coefficient K: steady interstitial velocity U/eps,
  // so eps dp/dz = -K U/eps - eps rho g, i.e. -dp/dz = K U / eps^2 + rho g inside the layer.
  const Grid grid = make_grid({0.02, 0.01, 0.1}, 5e-3, false);
  SolverOptions opt;
  opt.walls = WallType::kSlip;
  CellField eps = CellField::Ones(Eigen::Index(grid.cells()));
  CellField K = CellField::Zero(Eigen::Index(grid.cells()));
  const double K_bed = 2932.0 * 0.6;  // phi beta of the reference bed, kg/(m^3 s)
  for (int k = 4; k < 14; ++k)
    for (int j = 0; j < grid.n[1]; ++j)
      for (int i = 0; i < grid.n[0]; ++i) {
        eps[Eigen::Index(grid.cell(i, j, k))] = 0.4;
        K[Eigen::Index(grid.cell(i, j, k))] = K_bed;
      }
  Solver solver(grid, opt, eps);
  StepInput in;
  in.dt_s = 5e-4;
  in.void_fraction = &eps;
  in.drag_coefficient = &K;
  in.inlet_velocity_m_per_s = 0.5;
  test::run_to_steady(solver, in, 1e-10, 2000);
  const double dpdz =
      (test::layer_pressure(solver, 12) - test::layer_pressure(solver, 6)) / (6 * 5e-3);
  EXPECT_NEAR(-dpdz, K_bed * 0.5 / (0.4 * 0.4) + 1.2 * kG, 1e-6 * K_bed);
}

TEST(GasFlow, InletPressureCarriesTheDragOfTheLowestHalfCell) {
  // A bed filling the column (eps 0.4, so every face has the cells' eps) whose lowest cell
  // drags twice as hard: the drop is sum_c K_c U h / eps^2 (each cell's drag over its whole
  // height) plus the gas column. The inlet face has no momentum equation, so the lower half of
  // cell 0 is only in inlet_pressure_pa's half-cell balance; extrapolating the two lowest
  // layers linearly (what fluidisation did before) misses a quarter of cell 0's excess.
  const double h = 5e-3, U = 0.5, eps_bed = 0.4, K_bed = 2932.0 * 0.6, H = 0.1;
  const Grid grid = make_grid({0.02, 0.01, H}, h, false);
  SolverOptions opt;
  opt.walls = WallType::kSlip;
  CellField eps = CellField::Ones(Eigen::Index(grid.cells()));
  CellField K = CellField::Zero(Eigen::Index(grid.cells()));
  double sum_K = 0.0;
  for (int k = 0; k < grid.n[2]; ++k) {
    const double Kk = k == 0 ? 2.0 * K_bed : K_bed;
    sum_K += Kk;
    for (int j = 0; j < grid.n[1]; ++j)
      for (int i = 0; i < grid.n[0]; ++i) {
        eps[Eigen::Index(grid.cell(i, j, k))] = eps_bed;
        K[Eigen::Index(grid.cell(i, j, k))] = Kk;
      }
  }
  Solver solver(grid, opt, eps);
  StepInput in;
  in.dt_s = 5e-4;
  in.void_fraction = &eps;
  in.drag_coefficient = &K;
  in.inlet_velocity_m_per_s = U;
  test::run_to_steady(solver, in, 1e-10, 3000);
  const double gas_column = opt.density_kg_per_m3 * kG * H;
  const double exact = sum_K * U * h / (eps_bed * eps_bed);
  const double drop = solver.inlet_pressure_pa() - opt.outlet_pressure_pa - gas_column;
  EXPECT_NEAR(drop, exact, 1e-6 * exact);
  const double extrapolated =
      1.5 * test::layer_pressure(solver, 0) - 0.5 * test::layer_pressure(solver, 1);
  const double old_drop = extrapolated - opt.outlet_pressure_pa - gas_column;
  EXPECT_NEAR((exact - old_drop) / exact, 0.25 * K_bed / sum_K, 1e-6);
}

TEST(GasFlow, MassIsConservedToRoundOffWithMovingVoidFraction) {
  // A void-fraction wave travels through the domain (as a bed of particles would move); the
  // change of the gas mass must equal the net boundary flux, step by step.
  const Grid grid = make_grid({0.03, 0.01, 0.05}, 5e-3, false);  // 6 x 2 x 10
  SolverOptions opt;
  auto field = [&](double t) {
    CellField eps(Eigen::Index(grid.cells()));
    for (int k = 0; k < grid.n[2]; ++k)
      for (int j = 0; j < grid.n[1]; ++j)
        for (int i = 0; i < grid.n[0]; ++i) {
          const Eigen::Vector3d c = grid.cell_centre(i, j, k);
          eps[Eigen::Index(grid.cell(i, j, k))] =
              0.6 + 0.1 * std::sin(7.0 * t) +
              0.2 * std::sin(2 * std::numbers::pi * (c[2] / 0.05 - 3.0 * t)) *
                  std::cos(c[0] / 0.03 * 3.0 + 5 * t);
        }
    return eps;
  };
  // A bed-like drag coefficient that follows the solid fraction (Koch-Hill-sized, ~5e3).
  auto drag = [&](const CellField& eps) {
    CellField K = 2e4 * (1.0 - eps);
    return K;
  };
  Solver solver(grid, opt, field(0.0));
  const double dt = 2e-3;
  double mass_change = 0.0, net_flux = 0.0;
  const double m0 = solver.gas_mass_kg();
  double worst = 0.0;
  for (int s = 1; s <= 200; ++s) {
    const CellField eps = field(s * dt);
    StepInput in;
    in.dt_s = dt;
    const CellField K = drag(eps);
    in.void_fraction = &eps;
    in.drag_coefficient = &K;
    in.inlet_velocity_m_per_s = 0.8;
    const StepReport r = solver.step(in);
    mass_change += r.mass_change_kg;
    net_flux += (r.inflow_kg_per_s - r.outflow_kg_per_s) * dt;
    worst = std::max(worst, r.continuity_residual);
    EXPECT_NEAR(r.inflow_kg_per_s, 1.2 * 0.8 * 0.03 * 0.01, 1e-15);
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_NEAR(solver.gas_mass_kg() - m0, mass_change, 1e-15 * m0 * 200);
  EXPECT_NEAR(mass_change, net_flux, 1e-12 * m0);
  // Not trivially satisfied: the void fraction really moved the gas.
  EXPECT_GT(std::abs(mass_change), 1e-3 * m0);
}

TEST(GasFlow, VeryStrongDragStaysStable) {
  // K dt / rho ~ 4e3 (the paper's densest heavy bed, eps 0.35 at 1.13 m/s, has phi beta ~ 7e3,
  // K dt / rho ~ 3; this is 1500 times stiffer) in a bed layer whose void fraction jumps from 1 to
  // 0.35 and moves in time: an explicit drag would blow up in one step; the point-implicit one must
  // give the Darcy limit.
  const Grid grid = make_grid({0.02, 0.01, 0.08}, 5e-3, false);
  SolverOptions opt;
  const double K_bed = 1e7, dt = 5e-4;
  Solver solver(grid, opt, CellField::Ones(Eigen::Index(grid.cells())));
  StepInput in;
  in.dt_s = dt;
  in.inlet_velocity_m_per_s = 1.13;
  CellField eps, K;
  for (int s = 0; s < 400; ++s) {
    eps = CellField::Ones(Eigen::Index(grid.cells()));
    K = CellField::Zero(Eigen::Index(grid.cells()));
    const int top = s < 200 ? 6 + (s / 20) % 4 : 8;  // the bed surface moves, then rests
    for (int k = 2; k < top; ++k)
      for (int j = 0; j < grid.n[1]; ++j)
        for (int i = 0; i < grid.n[0]; ++i) {
          eps[Eigen::Index(grid.cell(i, j, k))] = 0.35;
          K[Eigen::Index(grid.cell(i, j, k))] = K_bed;
        }
    in.void_fraction = &eps;
    in.drag_coefficient = &K;
    const StepReport r = solver.step(in);
    ASSERT_TRUE(std::isfinite(r.max_pressure_correction_pa)) << "step " << s;
    // Pressures ~K U L / eps (1e6 Pa here) beside coefficients ~dt/rho in the free gas make the
    // pressure matrix span ~10 decades; its round-off leaves ~1e-10 of eps per step.
    ASSERT_LT(r.continuity_residual, 1e-9) << "step " << s;
  }
  ASSERT_TRUE(solver.pressure_pa().allFinite());
  ASSERT_TRUE(solver.face_velocity(2).allFinite());
  // Inside the bed the gas moves at U/eps and the pressure drop is K U / eps^2 (+ rho g).
  const double w = solver.face_velocity(2)[Eigen::Index(grid.face(2, 1, 1, 5))];
  EXPECT_NEAR(w, 1.13 / 0.35, 1e-6);
  const double dpdz =
      (test::layer_pressure(solver, 6) - test::layer_pressure(solver, 3)) / (3 * 5e-3);
  EXPECT_NEAR(-dpdz / (K_bed * 1.13 / (0.35 * 0.35)), 1.0, 1e-6);
  EXPECT_GT(K_bed * dt / opt.density_kg_per_m3, 1e3);
}

}  // namespace
}  // namespace fingering::gas
