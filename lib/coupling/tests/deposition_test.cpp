// Void fraction from particles: the solid volume is conserved to round-off wherever the particles
// are (walls, periodic x), the cell weights are continuous in the particle position, and they are
// the cell integrals of the coarse-graining kernel's marginal (checked by brute-force quadrature).
#include "fingering/coupling/deposition.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "fingering/core/error.hpp"
#include "fingering/coupling/exchange.hpp"
#include "fingering/testing/input_error.hpp"

namespace fingering::coupling {
namespace {

gas::Grid test_grid(bool periodic_x) {
  return gas::make_grid({0.04, 0.01, 0.05}, 5e-3, periodic_x);
}  // 8 x 2 x 10

TEST(Deposition, AxisWeightsAreCellIntegralsOfTheKernelMarginal) {
  for (auto type : {coarsegrain::KernelType::kHeaviside, coarsegrain::KernelType::kLucy}) {
    const gas::Grid grid = test_grid(false);
    DepositionOptions opt;
    opt.kernel = type;
    opt.width_m = 4e-3;
    const Deposition dep(grid, opt);
    const coarsegrain::Kernel kernel(type, 4e-3);
    const double x = 0.0123;  // away from the walls: no images
    const AxisWeights aw = dep.axis_weights(0, x);
    ASSERT_EQ(aw.count, 3);
    for (int q = 0; q < aw.count; ++q) {
      const int cell = aw.cell[std::size_t(q)];
      const double w = aw.weight[std::size_t(q)];
      const double a = cell * 5e-3, b = a + 5e-3;
      const int n = 200000;
      double sum = 0.0;
      for (int k = 0; k < n; ++k)
        sum += kernel.reduced(1, std::abs(a + (k + 0.5) * (b - a) / n - x));
      EXPECT_NEAR(w, sum * (b - a) / n, 1e-10) << "cell " << cell;
    }
  }
}

TEST(Deposition, NarrowHeavisideAtACellCentreStaysInItsCell) {
  const gas::Grid grid = test_grid(false);
  DepositionOptions opt;
  opt.kernel = coarsegrain::KernelType::kHeaviside;
  opt.width_m = 1e-3;
  const Deposition dep(grid, opt);
  std::vector<CellWeight> w;
  dep.weights(grid.cell_centre(3, 1, 4), w);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].cell, grid.cell(3, 1, 4));
  EXPECT_NEAR(w[0].weight, 1.0, 1e-15);
}

TEST(Deposition, SolidVolumeIsConservedEverywhere) {
  for (bool periodic : {false, true}) {
    const gas::Grid grid = test_grid(periodic);
    CouplerOptions opt;
    const Coupler coupler(grid, opt);
    std::mt19937 rng(12);
    std::uniform_real_distribution<double> ux(0.0, 0.04), uy(0.0, 0.01), uz(0.0, 0.05),
        ur(0.5e-3, 0.95e-3);
    std::vector<Eigen::Vector3d> x;
    std::vector<double> r;
    double total = 0.0;
    for (int i = 0; i < 300; ++i) {
      r.push_back(ur(rng));
      // Centres from touching a wall (or, periodic, across the x boundary) to the middle.
      Eigen::Vector3d c(ux(rng), uy(rng), uz(rng));
      if (!periodic) c[0] = std::clamp(c[0], r.back(), 0.04 - r.back());
      c[1] = std::clamp(c[1], r.back(), 0.01 - r.back());
      c[2] = std::clamp(c[2], r.back(), 0.05 - r.back());
      x.push_back(c);
      total += 4.0 / 3.0 * std::numbers::pi * std::pow(r.back(), 3);
    }
    const VoidFraction vf = coupler.void_fraction({x, {}, r});
    EXPECT_NEAR(vf.solid_volume_m3.sum() / total, 1.0, 1e-12) << "periodic " << periodic;
    EXPECT_TRUE((vf.void_fraction > 0.0).all() && (vf.void_fraction <= 1.0).all());
  }
}

TEST(Deposition, FieldIsContinuousAsAParticleCrossesFaces) {
  // One particle moves along a path that crosses x, y and z faces and passes next to the walls;
  // after every step of 1e-6 m no cell's weight may change by more than the kernel's slope
  // allows (|dw/dx| <= 2 max psi_1 = 2.6 / c for Lucy), while the volume stays exact.
  const gas::Grid grid = test_grid(false);
  DepositionOptions opt;  // Lucy, support = one cell
  const Deposition dep(grid, opt);
  const double c = dep.kernel().support_m(), step = 1e-6;
  std::vector<double> prev(grid.cells(), 0.0), now(grid.cells(), 0.0);
  std::vector<CellWeight> w;
  const Eigen::Vector3d a(0.9e-3, 0.9e-3, 0.012), b(0.021, 0.0091, 0.0331);
  const int steps = static_cast<int>((b - a).norm() / step);
  double worst_jump = 0.0, worst_sum = 0.0;
  for (int s = 0; s <= steps; ++s) {
    const Eigen::Vector3d x = a + (b - a) * (double(s) / steps);
    std::fill(now.begin(), now.end(), 0.0);
    dep.weights(x, w);
    double sum = 0.0;
    for (const auto& cw : w) {
      now[cw.cell] += cw.weight;
      sum += cw.weight;
    }
    worst_sum = std::max(worst_sum, std::abs(sum - 1.0));
    if (s > 0)
      for (std::size_t i = 0; i < now.size(); ++i)
        worst_jump = std::max(worst_jump, std::abs(now[i] - prev[i]));
    std::swap(prev, now);
  }
  const double per_step = (b - a).norm() / steps;
  EXPECT_LT(worst_sum, 1e-13);
  EXPECT_LT(worst_jump, 3.0 * 2.6 / c * per_step) << "a jump of " << worst_jump;  // 3 axes at most
  EXPECT_GT(worst_jump, 0.0);
}

TEST(Deposition, RejectsAKernelWiderThanTheContainer) {
  const gas::Grid grid = test_grid(false);
  DepositionOptions opt;
  opt.width_m = 0.02;  // > 10 mm depth
  try {
    Deposition dep(grid, opt);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds the gas domain (0.01 m along axis y)"),
              std::string::npos)
        << e.what();
  }
}

TEST(Exchange, MomentumGivenToTheGasEqualsTheDragOnTheParticles) {
  // With a uniform gas velocity and pressure gradient, the gas's cell sums and the particle
  // forces must agree exactly: sum_c (K_sl u - f_explicit) V_c = sum_p K_p (u - v_p), and the
  // pressure forces are -V_p grad p.
  const gas::Grid grid = test_grid(true);
  CouplerOptions opt;
  const Coupler coupler(grid, opt);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<Eigen::Vector3d> x, v;
  std::vector<double> r;
  for (int i = 0; i < 200; ++i) {
    r.push_back(0.6e-3 + 0.3e-3 * u01(rng));
    x.emplace_back(
        0.04 * u01(rng), r.back() + (0.01 - 2 * r.back()) * u01(rng), 0.01 + 0.02 * u01(rng));
    v.emplace_back(0.1 * (u01(rng) - 0.5), 0.1 * (u01(rng) - 0.5), 0.3 * (u01(rng) - 0.5));
  }
  const ParticleView view{x, v, r};
  const VoidFraction vf = coupler.void_fraction(view);
  const Eigen::Vector3d u0(0.05, -0.02, 1.3), gp(3.0, 0.0, -2000.0);
  gas::CellVectorField U(Eigen::Index(grid.cells()), 3), G(Eigen::Index(grid.cells()), 3);
  U.rowwise() = u0.array().transpose();
  G.rowwise() = gp.array().transpose();
  const ParticleForces f = coupler.exchange(view, U, G, vf.void_fraction);
  Eigen::Vector3d drag_on_particles = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < x.size(); ++i) {
    drag_on_particles += f.drag_coefficient_kg_per_s[i] * (u0 - v[i]);
    const double V = 4.0 / 3.0 * std::numbers::pi * std::pow(r[i], 3);
    EXPECT_NEAR((f.pressure_force_n[i] + V * gp).norm(), 0.0, 1e-12 * V * gp.norm());
    EXPECT_NEAR((f.gas_velocity_m_per_s[i] - u0).norm(), 0.0, 1e-12);
    EXPECT_GT(f.drag_coefficient_kg_per_s[i], 0.0);
  }
  const double Vc = grid.cell_volume_m3();
  Eigen::Vector3d lost_by_gas = Eigen::Vector3d::Zero();
  for (Eigen::Index c = 0; c < Eigen::Index(grid.cells()); ++c)
    lost_by_gas += Vc * (f.drag_coefficient_kg_per_m3_s[c] * u0 -
                         f.explicit_force_n_per_m3.row(c).matrix().transpose());
  EXPECT_NEAR((lost_by_gas - drag_on_particles).norm(), 0.0, 1e-12 * drag_on_particles.norm());
}

TEST(Exchange, RejectsMismatchedParticleArrays) {
  const gas::Grid grid = test_grid(false);
  const Coupler coupler(grid, CouplerOptions{});
  std::vector<Eigen::Vector3d> x(3, Eigen::Vector3d(0.01, 0.005, 0.01));
  std::vector<double> r(2, 1e-3);
  // Arrays of different lengths are the caller's bug: an assertion, not bad input.
  EXPECT_THROW(coupler.void_fraction({x, {}, r}), std::logic_error);
  r.push_back(-1e-3);
  EXPECT_INPUT_ERROR(coupler.void_fraction({x, {}, r}),
                     "coupling: particle 2 has radius -0.001 m or a non-finite position; expected "
                     "a radius > 0 and a finite position");
}

}  // namespace
}  // namespace fingering::coupling
