// The gas solver and the drag law together: a fixed packed bed's pressure drop (Koch-Hill,
// model A, and near Ergun), and one particle settling in still gas to the drag law's terminal
// velocity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "fingering/coupling/drag.hpp"
#include "fingering/coupling/exchange.hpp"
#include "fingering/gas/grid.hpp"
#include "fingering/gas/solver.hpp"

namespace fingering::coupling {
namespace {

constexpr double kRho = 1.2, kMu = 1.8e-5, kG = 9.81;

double layer_pressure(const gas::Solver& s, int k) {
  const gas::Grid& g = s.grid();
  double sum = 0.0;
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i) sum += s.pressure_pa()[Eigen::Index(g.cell(i, j, k))];
  return sum / (g.n[0] * g.n[1]);
}

TEST(CoupledGas, PackedBedPressureDropFollowsKochHillAndLiesNearErgun) {
  // 10 x 2 x 40 cells of 5 mm (the paper's depth and height); a bed of eps = 0.4
  // between z = 25 and 125 mm whose K_sl = phi beta (Koch-Hill at the interstitial slip U/eps),
  // no-slip side walls as in the generator.
  const gas::Grid grid = gas::make_grid({0.05, 0.01, 0.2}, 5e-3, false);
  const double d = 1.7e-3, eps_bed = 0.4;
  for (double U : {0.2, 0.5, 0.9}) {
    gas::CellField eps = gas::CellField::Ones(Eigen::Index(grid.cells()));
    gas::CellField K = gas::CellField::Zero(Eigen::Index(grid.cells()));
    const KochHill kh = koch_hill(d, eps_bed, U / eps_bed, kRho, kMu);
    for (int k = 5; k < 25; ++k)
      for (int j = 0; j < grid.n[1]; ++j)
        for (int i = 0; i < grid.n[0]; ++i) {
          eps[Eigen::Index(grid.cell(i, j, k))] = eps_bed;
          K[Eigen::Index(grid.cell(i, j, k))] = (1.0 - eps_bed) * kh.beta;
        }
    gas::SolverOptions opt;
    gas::Solver solver(grid, opt, eps);
    gas::StepInput in;
    in.dt_s = 5e-4;
    in.void_fraction = &eps;
    in.drag_coefficient = &K;
    in.inlet_velocity_m_per_s = U;
    solver.set_hydrostatic_pressure(in.body_acceleration_m_per_s2);
    for (int s = 0; s < 40; ++s) solver.step(in);  // the bed responds within a few steps
    // Pressure gradient in the bed's interior (between layers 8 and 22), hydrostatics removed.
    const double dpdz =
        -(layer_pressure(solver, 22) - layer_pressure(solver, 8)) / (14 * 5e-3) - kRho * kG;
    const double law = fixed_bed_pressure_gradient(d, eps_bed, U, kRho, kMu);
    const double ergun = ergun_pressure_gradient(d, eps_bed, U, kRho, kMu);
    std::printf(
        "U = %.2f m/s: gas solver %.1f Pa/m, phi beta U / eps^2 = %.1f Pa/m, Ergun %.1f Pa/m\n",
        U,
        dpdz,
        law,
        ergun);
    EXPECT_NEAR(dpdz / law, 1.0, 0.01) << "U = " << U;
    if (U == 0.5) {
      EXPECT_NEAR(dpdz, 5.50e3, 50.0);
      EXPECT_NEAR(dpdz / ergun, 1.0, 0.01);
    }
  }
}

TEST(CoupledGas, BedOfParticlesTwoWayCoupledGivesTheFixedBedBalance) {
  // The whole chain at once: particles at rest on a lattice -> void fraction -> gas step ->
  // exchange (Koch-Hill at the sampled slip) -> K_sl -> gas step ... until steady. The lattice
  // (spacing h/3, d = 1.744 mm: phi = pi d^3 / (6 a^3) = 0.6) repeats with the cells, so the
  // interior cells get phi = 0.6 exactly. There the steady gas must show
  // -dp/dz - rho g = phi beta U / eps^2 (beta at slip U/eps), and each particle must feel, per
  // Eq. (6), f_z = V_p (rho g + G / phi) with G that dynamic gradient: the pressure-gradient
  // force plus the drag.
  gas::Grid grid = gas::make_grid({0.01, 0.01, 0.15}, 5e-3, true);  // periodic x
  const double h = 5e-3, a = h / 3, phi = 0.6;
  const double d = a * std::cbrt(6.0 * phi / std::numbers::pi), U = 0.5;
  std::vector<Eigen::Vector3d> x, v;
  std::vector<double> radius;
  for (int k = 0; k < 60; ++k)  // z from 25 to 125 mm
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i) {
        x.emplace_back((i + 0.5) * a, (j + 0.5) * a, 0.025 + (k + 0.5) * a);
        v.emplace_back(Eigen::Vector3d::Zero());
        radius.push_back(d / 2);
      }
  const ParticleView view{x, v, radius};
  const Coupler coupler(grid, CouplerOptions{});
  const VoidFraction vf = coupler.void_fraction(view);
  const Eigen::Index interior = Eigen::Index(grid.cell(0, 0, 12));
  EXPECT_NEAR(vf.void_fraction[interior], 1.0 - phi, 1e-12);
  gas::Solver solver(grid, gas::SolverOptions{}, vf.void_fraction);
  gas::StepInput in;
  in.dt_s = 5e-4;
  in.void_fraction = &vf.void_fraction;
  in.inlet_velocity_m_per_s = U;
  solver.set_hydrostatic_pressure(in.body_acceleration_m_per_s2);
  ParticleForces f;
  for (int s = 0; s < 60; ++s) {
    f = coupler.exchange(
        view, solver.cell_velocity(), solver.pressure_gradient(), vf.void_fraction);
    in.drag_coefficient = &f.drag_coefficient_kg_per_m3_s;
    in.explicit_force = &f.explicit_force_n_per_m3;
    solver.step(in);
  }
  f = coupler.exchange(view, solver.cell_velocity(), solver.pressure_gradient(), vf.void_fraction);
  const double G =
      -(layer_pressure(solver, 20) - layer_pressure(solver, 10)) / (10 * h) - kRho * kG;
  const double law = fixed_bed_pressure_gradient(d, 1.0 - phi, U, kRho, kMu);
  std::printf("two-way bed: -dp/dz - rho g = %.1f Pa/m, phi beta U / eps^2 = %.1f Pa/m\n", G, law);
  EXPECT_NEAR(G / law, 1.0, 0.005);
  // A particle in the middle of the bed (z = 75 mm).
  const std::size_t mid = std::size_t(30 * 36 + 2 * 6 + 3);
  const double Vp = std::numbers::pi / 6 * d * d * d;
  EXPECT_NEAR(f.force_n[mid][2] / (Vp * (kRho * kG + G / phi)), 1.0, 0.005);
  EXPECT_NEAR(f.void_fraction[mid], 1.0 - phi, 1e-9);
}

// Koch-Hill's dilute branch (phi < 0.4) written out again for the expected terminal velocity.
double terminal_velocity(double d, double rho_p, double eps) {
  const double phi = 1.0 - eps, nu = kMu / kRho;
  const double F0 = (1 + 3 * std::sqrt(phi / 2) + 135.0 / 64 * phi * std::log(phi) + 16.14 * phi) /
                    (1 + 0.681 * phi - 8.48 * phi * phi + 8.16 * phi * phi * phi);
  const double F3 = 0.0673 + 0.212 * phi + 0.0232 / std::pow(eps, 5);
  const double V = std::numbers::pi / 6 * d * d * d;
  auto net = [&](double v) {
    const double F = eps * (F0 + 0.5 * F3 * d * eps * v / nu);
    return V * 18 * nu * kRho * eps * F / (d * d) * v - (rho_p - kRho) * V * kG;
  };
  double lo = 0.0, hi = 100.0;
  for (int i = 0; i < 200; ++i) (net(0.5 * (lo + hi)) < 0 ? lo : hi) = 0.5 * (lo + hi);
  return 0.5 * (lo + hi);
}

TEST(CoupledGas, SingleParticleSettlesAtTheDragLawsTerminalVelocity) {
  // Still gas in a closed-bottom column (inlet velocity 0): the solver's pressure is hydrostatic,
  // so -V_p grad p is the buoyancy. A light particle of the paper (1.7 mm, 2500 kg/m^3) falls
  // from rest under gravity, -V_p grad p and Koch-Hill drag sampled through the coupler; its z is
  // wrapped over two cells so that it keeps crossing faces. Semi-implicit Euler on v.
  const gas::Grid grid = gas::make_grid({0.02, 0.01, 0.04}, 5e-3, false);
  gas::Solver solver(grid, gas::SolverOptions{}, gas::CellField::Ones(Eigen::Index(grid.cells())));
  const double d = 1.7e-3, rho_p = 2500.0, r = d / 2, V = std::numbers::pi / 6 * d * d * d,
               m = rho_p * V;
  CouplerOptions copt;
  const Coupler coupler(grid, copt);
  std::vector<Eigen::Vector3d> x{Eigen::Vector3d(0.0101, 0.0049, 0.02)}, v{Eigen::Vector3d::Zero()};
  std::vector<double> radius{r};
  const ParticleView view{x, v, radius};
  VoidFraction vf = coupler.void_fraction(view);
  gas::StepInput in;
  in.dt_s = 5e-4;
  in.void_fraction = &vf.void_fraction;
  for (int s = 0; s < 20; ++s) solver.step(in);  // settle the hydrostatic pressure
  const gas::CellVectorField U = solver.cell_velocity(), G = solver.pressure_gradient();
  const double dt = 5e-4;
  double v_sum = 0.0, vt_sum = 0.0;
  int samples = 0;
  for (int s = 0; s < 8000; ++s) {  // 4 s, ~6 relaxation times v_t / g
    vf = coupler.void_fraction(view);
    const ParticleForces f = coupler.exchange(view, U, G, vf.void_fraction);
    const double K = f.drag_coefficient_kg_per_s[0];
    const Eigen::Vector3d external =
        m * Eigen::Vector3d(0, 0, -kG) + f.pressure_force_n[0] + K * f.gas_velocity_m_per_s[0];
    v[0] = (m * v[0] + dt * external) / (m + dt * K);
    x[0] += dt * v[0];
    x[0][2] = 0.015 + std::fmod(x[0][2] - 0.015 + 1.0, 0.01);  // wrap into [15, 25) mm
    if (s >= 7000) {
      v_sum += -v[0][2];
      vt_sum += terminal_velocity(d, rho_p, f.void_fraction[0]);
      ++samples;
    }
  }
  const double v_end = v_sum / samples, v_t = vt_sum / samples;
  std::printf("settling: %.4f m/s, drag law %.4f m/s\n", v_end, v_t);
  EXPECT_NEAR(v_end / v_t, 1.0, 0.02);
  EXPECT_GT(v_t, 1.0);  // a real fall, not a particle stuck at rest
}

}  // namespace
}  // namespace fingering::coupling
