#pragma once
// Shared helpers of the gas tests.
#include "fingering/gas/solver.hpp"

namespace fingering::gas::test {

/// Runs steps with fixed inputs until the largest pressure correction falls below tol_pa or
/// max_steps pass; returns the number of steps taken.
inline int run_to_steady(Solver& solver, const StepInput& input, double tol_pa, int max_steps) {
  for (int s = 1; s <= max_steps; ++s) {
    const StepReport r = solver.step(input);
    if (r.max_pressure_correction_pa < tol_pa && s > 10) return s;
  }
  return max_steps;
}

/// Mean over x and y of the pressure in layer k.
inline double layer_pressure(const Solver& solver, int k) {
  const Grid& g = solver.grid();
  double sum = 0.0;
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i) sum += solver.pressure_pa()[Eigen::Index(g.cell(i, j, k))];
  return sum / (g.n[0] * g.n[1]);
}

}  // namespace fingering::gas::test
