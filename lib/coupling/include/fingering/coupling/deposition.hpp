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
// Each 1D integral is taken piecewise between the cell faces, the kernel's support ends and the
// particle's centre, by 4-point Gauss-Legendre: exact for the Heaviside (psi_1 quadratic) and
// Lucy (psi_1 a polynomial of degree 6 in |t|) kernels. Hence
//   - the weights of a particle sum to 1 (to round-off): total solid volume is conserved;
//   - each weight is a continuous function of the particle position (C^1 for Heaviside, C^3 for
//     Lucy): a particle crossing a face moves its volume across gradually, no jolt. (The "centre"
//     model jumps by V_p/V_c, CFDEM's "divided" model by V_p/(29 V_c) per marker point.)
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
  coarsegrain::KernelType kernel = coarsegrain::KernelType::Lucy;
  /// Kernel width (coarsegrain convention: support radius for Heaviside and Lucy, standard
  /// deviation for the Gaussian), m; 0: the largest cell size of the grid.
  double width_m = 0.0;
};

struct CellWeight {
  std::size_t cell = 0;
  double weight = 0.0;
};

class Deposition {
 public:
  /// Throws InputError for a negative or non-finite width, or a kernel whose support exceeds
  /// the domain along a walled axis (one reflection must suffice).
  Deposition(const gas::Grid& grid, const DepositionOptions& options);

  const gas::Grid& grid() const { return grid_; }
  const coarsegrain::Kernel& kernel() const { return kernel_; }

  /// The cells a particle centred at x_m (grid frame) touches and their weights (summing to 1),
  /// written to `out` (cleared first). Positions outside the grid are clamped onto it along walled
  /// axes and wrapped along a periodic x.
  void weights(const Eigen::Vector3d& x_m, std::vector<CellWeight>& out) const;

  /// 1D weights along `axis` for coordinate x (grid frame): pairs (cell index along the axis,
  /// weight), images folded in. Exposed for tests.
  std::vector<std::pair<int, double>> axis_weights(int axis, double x_m) const;

 private:
  gas::Grid grid_;
  coarsegrain::Kernel kernel_;
};

}  // namespace fingering::coupling
