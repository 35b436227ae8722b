// Wall time of one coupling step of the gas (docs/gas.md, "Speed") at the paper's scale: a
// 200 x 10 x 300 mm container in 5 mm cells (40 x 2 x 60) holding N particles (default 194,000,
// about the paper's bed: 200 mm of the two species at a solid fraction ~0.6) placed at random
// in the lower 200 mm. Times, best of R repetitions: the kernel weights, the void fraction, one
// gas step and the exchange, and the old path (weights computed again by each of void_fraction
// and exchange).
//   fingering_bench_gas_exchange [N] [R]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <span>
#include <vector>

#include "fingering/coupling/exchange.hpp"
#include "fingering/gas/grid.hpp"
#include "fingering/gas/solver.hpp"

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}
}  // namespace

int main(int argc, char** argv) {
  using namespace fingering;
  const std::size_t n = argc > 1 ? std::size_t(std::atol(argv[1])) : 194000;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 3;
  const gas::Grid grid = gas::make_grid({0.2, 0.01, 0.3}, 5e-3, false);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<Eigen::Vector3d> x(n), v(n);
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool heavy = i % 4 != 0;  // ~3 heavy per light by number, as the paper's layers
    r[i] = (heavy ? 0.58e-3 : 0.85e-3) * (0.9 + 0.2 * u01(rng));
    x[i] = {r[i] + (0.2 - 2 * r[i]) * u01(rng),
            r[i] + (0.01 - 2 * r[i]) * u01(rng),
            r[i] + (0.2 - 2 * r[i]) * u01(rng)};
    v[i] = {0.01 * (u01(rng) - 0.5), 0.01 * (u01(rng) - 0.5), 0.01 * (u01(rng) - 0.5)};
  }
  const coupling::ParticleView view{std::span<const Eigen::Vector3d>(x),
                                    std::span<const Eigen::Vector3d>(v),
                                    std::span<const double>(r)};
  const coupling::Coupler coupler(grid, coupling::CouplerOptions{});
  const coupling::VoidFraction vf0 = coupler.void_fraction(view);
  gas::Solver solver(grid, gas::SolverOptions{}, vf0.void_fraction);
  const Eigen::Vector3d g(0, 0, -9.81);
  solver.set_hydrostatic_pressure(g);
  coupling::ParticleForces f =
      coupler.exchange(view, solver.cell_velocity(), solver.pressure_gradient(), vf0.void_fraction);
  double best_w = 1e9, best_vf = 1e9, best_gas = 1e9, best_ex = 1e9, best_old = 1e9;
  coupling::ParticleWeights w;  // reused, as GasCoupling does
  for (int k = 0; k < reps; ++k) {
    auto t = Clock::now();
    coupler.weights(view, w);
    best_w = std::min(best_w, since(t));
    t = Clock::now();
    const coupling::VoidFraction vf = coupler.void_fraction(view, w);
    best_vf = std::min(best_vf, since(t));
    t = Clock::now();
    gas::StepInput in;
    in.dt_s = 5e-4;
    in.void_fraction = &vf.void_fraction;
    in.drag_coefficient = &f.drag_coefficient_kg_per_m3_s;
    in.explicit_force = &f.explicit_force_n_per_m3;
    in.inlet_velocity_m_per_s = 1.13;
    in.body_acceleration_m_per_s2 = g;
    solver.step(in);
    best_gas = std::min(best_gas, since(t));
    t = Clock::now();
    f = coupler.exchange(
        view, solver.cell_velocity(), solver.pressure_gradient(), solver.void_fraction(), w);
    best_ex = std::min(best_ex, since(t));
    t = Clock::now();
    const coupling::VoidFraction vf2 = coupler.void_fraction(view);
    const coupling::ParticleForces f2 = coupler.exchange(
        view, solver.cell_velocity(), solver.pressure_gradient(), solver.void_fraction());
    best_old = std::min(best_old, since(t));
    if (vf2.void_fraction.size() != vf.void_fraction.size() || f2.force_n.size() != n) return 1;
  }
  std::printf(
      "particles %zu, grid %d x %d x %d, best of %d\n", n, grid.n[0], grid.n[1], grid.n[2], reps);
  std::printf(
      "weights %.4f s, void fraction %.4f s, gas step %.4f s, exchange %.4f s: "
      "total %.4f s per coupling step\n",
      best_w,
      best_vf,
      best_gas,
      best_ex,
      best_w + best_vf + best_gas + best_ex);
  std::printf("void fraction + exchange each computing the weights: %.4f s (+ gas %.4f s)\n",
              best_old,
              best_gas);
  return 0;
}
