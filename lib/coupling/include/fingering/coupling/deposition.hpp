#pragma once
// How a particle is spread over the cells of the gas grid (void fraction, Eq. 5's cell sums) and
// how the gas is sampled at a particle: one set of weights w_c(x_p) for both, so that what the
// particles give the gas and what they take from it are the same cell averages.
//
// The weights: the particle's volume is spread with the smoothing kernel
//   W(r) = psi_1(r_x) psi_1(r_y) psi_1(r_z),
// the tensor product of the 1D marginal psi_1 of a coarse-graining kernel of lib/coarsegrain
// (coarsegrain::Kernel::reduced(1, .), not a second copy of it), and each cell gets the integral
// of W over the cell:  w_c = prod_a int_{cell_a} psi_1(t - x_a) dt.
// Each 1D integral is a difference of the kernel's cumulative integral
// Phi(t) = int_{-R}^{t} psi_1, tabulated once (2048 intervals over the support, each integrated by
// 4-point Gauss-Legendre, exact for the Heaviside and Lucy polynomials) and interpolated by cubic
// Hermite with Phi' = psi_1 (error ~1e-12). Hence
//   - the weights of a particle telescope to Phi(R) - Phi(-R) = 1 exactly (to round-off, however
//     the table is interpolated): total solid volume is conserved;
//   - each weight is a continuous, C^1 function of the particle position: a particle crossing a
//     face moves its volume across gradually, no jolt. (The "centre" model jumps by V_p/V_c,
//     CFDEM's "divided" model by V_p/(29 V_c) per marker point.)
// Walls: the part of W beyond a wall, inlet or outlet plane is reflected back into the domain (the
// mirror image), so nothing is lost; a periodic x wraps around.
// The kernel is wider than a particle on purpose (default support = one cell): with support
// radius R and cell size h a particle touches at most ceil(2R/h) + 1 cells per axis.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

#include "fingering/coarsegrain/kernel.hpp"
#include "fingering/gas/grid.hpp"

namespace fingering::coupling {

struct DepositionOptions {
  coarsegrain::KernelType kernel = coarsegrain::KernelType::kLucy;
  /// Kernel width (coarsegrain convention: support radius for Heaviside and Lucy, standard
  /// deviation for the Gaussian), m; 0: the largest cell size of the grid.
  double width_m = 0.0;
};

/// 1D weights of one axis: cells (index along the axis) and weights, images folded in.
struct AxisWeights {
  static constexpr int kMax = 16;
  int count = 0;
  std::array<int, kMax> cell{};
  std::array<double, kMax> weight{};
};

struct CellWeight {
  std::size_t cell = 0;
  double weight = 0.0;
};

class Deposition {
 public:
  /// Throws InputError for a negative or non-finite width, a kernel whose support exceeds the
  /// domain along a walled axis (one reflection must suffice) or spans more than
  /// AxisWeights::kMax - 2 cells.
  Deposition(const gas::Grid& grid, const DepositionOptions& options);

  const gas::Grid& grid() const { return grid_; }
  const coarsegrain::Kernel& kernel() const { return kernel_; }

  /// The cells a particle centred at x_m (grid frame) touches and their weights (summing to 1),
  /// written to `out` (cleared first). Positions outside the grid are clamped onto it along walled
  /// axes and wrapped along a periodic x.
  void weights(const Eigen::Vector3d& x_m, std::vector<CellWeight>& out) const;
  /// As weights(), appended to `out` (not cleared): many particles into one array.
  void append_weights(const Eigen::Vector3d& x_m, std::vector<CellWeight>& out) const;

  /// 1D weights along `axis` for coordinate x (grid frame). Exposed for tests.
  AxisWeights axis_weights(int axis, double x_m) const;

  /// Phi(t) = int_{-R}^{t} psi_1 (0 below -R, 1 above R), from the table.
  double cumulative(double t_m) const;

 private:
  gas::Grid grid_;
  coarsegrain::Kernel kernel_;
  double support_m_ = 0.0;
  double node_spacing_m_ = 0.0;
  std::vector<double> cdf_;      ///< Phi at the nodes -R + i dt, i = 0..kIntervals
  std::vector<double> density_;  ///< psi_1 at the nodes
};

}  // namespace fingering::coupling
