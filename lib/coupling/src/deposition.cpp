#include "fingering/coupling/deposition.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "fingering/core/error.hpp"

namespace fingering::coupling {

namespace {

coarsegrain::Kernel make_kernel(const gas::Grid& grid, const DepositionOptions& options) {
  if (!std::isfinite(options.width_m) || options.width_m < 0.0) {
    std::ostringstream msg;
    msg << "void-fraction kernel width = " << options.width_m
        << " m: expected a finite width >= 0 (0: one cell)";
    throw InputError(msg.str());
  }
  const double w = options.width_m > 0.0 ? options.width_m : grid.spacing_m.maxCoeff();
  return coarsegrain::Kernel(options.kernel, w);
}

// 4-point Gauss-Legendre on [-1, 1]: exact for polynomials up to degree 7.
constexpr std::array<double, 4> kX = {
    -0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
constexpr std::array<double, 4> kW = {
    0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
// Even, so that t = 0 (where |t| makes psi_1 non-polynomial) is a node.
constexpr int kIntervals = 2048;

}  // namespace

Deposition::Deposition(const gas::Grid& grid, const DepositionOptions& options)
    : grid_(grid), kernel_(make_kernel(grid, options)) {
  support_m_ = kernel_.support_m();
  for (int a = 0; a < 3; ++a) {
    const double L = grid.n[std::size_t(a)] * grid.spacing_m[a];
    if (!grid.periodic(a) && support_m_ > L) {
      std::ostringstream msg;
      msg << "void-fraction kernel support " << support_m_ << " m exceeds the gas domain (" << L
          << " m along axis "
          << "xyz"[a] << "); expected a kernel no wider than the container";
      throw InputError(msg.str());
    }
    if (2.0 * support_m_ / grid.spacing_m[a] + 2.0 > AxisWeights::kMax) {
      std::ostringstream msg;
      msg << "void-fraction kernel support " << support_m_ << " m spans more than "
          << AxisWeights::kMax - 2 << " cells of " << grid.spacing_m[a]
          << " m; expected a narrower kernel";
      throw InputError(msg.str());
    }
  }
  node_spacing_m_ = 2.0 * support_m_ / kIntervals;
  cdf_.assign(kIntervals + 1, 0.0);
  density_.assign(kIntervals + 1, 0.0);
  for (int i = 0; i <= kIntervals; ++i)
    density_[std::size_t(i)] = kernel_.reduced(1, std::abs(-support_m_ + i * node_spacing_m_));
  for (int i = 0; i < kIntervals; ++i) {
    const double a = -support_m_ + i * node_spacing_m_;
    const double half = 0.5 * node_spacing_m_, mid = a + half;
    double piece = 0.0;
    for (std::size_t q = 0; q < 4; ++q)
      piece += kW[q] * half * kernel_.reduced(1, std::abs(mid + half * kX[q]));
    cdf_[std::size_t(i) + 1] = cdf_[std::size_t(i)] + piece;
  }
  // Exact for polynomial kernels up to round-off; the Gaussian's quadrature is not exact, so the
  // table is scaled to end at exactly 1 (a particle's weights then sum to 1 for every kernel).
  const double total = cdf_.back();
  for (double& c : cdf_) c /= total;
  for (double& d : density_) d /= total;
  cdf_.back() = 1.0;
}

double Deposition::cumulative(double t) const {
  if (t <= -support_m_) return 0.0;
  if (t >= support_m_) return 1.0;
  const double u = (t + support_m_) / node_spacing_m_;
  const int i = std::min(static_cast<int>(u), kIntervals - 1);
  const double s = u - i, s2 = s * s, s3 = s2 * s;
  const std::size_t k = std::size_t(i);
  // Cubic Hermite on [t_i, t_i+1] with Phi' = psi_1.
  return (2 * s3 - 3 * s2 + 1) * cdf_[k] + (s3 - 2 * s2 + s) * node_spacing_m_ * density_[k] +
         (-2 * s3 + 3 * s2) * cdf_[k + 1] + (s3 - s2) * node_spacing_m_ * density_[k + 1];
}

AxisWeights Deposition::axis_weights(int axis, double x) const {
  const int n = grid_.n[std::size_t(axis)];
  const double h = grid_.spacing_m[axis];
  const double L = n * h;
  const double R = support_m_;
  double s = x - grid_.lo[axis];
  if (grid_.periodic(axis)) {
    s = std::fmod(s, L);
    if (s < 0.0) s += L;
  } else {
    s = std::clamp(s, 0.0, L);
  }
  AxisWeights out;
  const int first = static_cast<int>(std::floor((s - R) / h));
  const int last = static_cast<int>(std::floor((s + R) / h));
  double lower = cumulative(first * h - s);
  for (int m = first; m <= last; ++m) {
    const double upper = cumulative((m + 1) * h - s);
    const double w = upper - lower;  // consecutive differences telescope to exactly 1
    lower = upper;
    if (w == 0.0) continue;
    int cell = m;
    if (grid_.periodic(axis)) {
      cell = ((m % n) + n) % n;
    } else if (m < 0) {
      cell = -m - 1;  // mirror image across the low plane
    } else if (m >= n) {
      cell = 2 * n - 1 - m;  // mirror image across the high plane
    }
    int slot = 0;
    while (slot < out.count && out.cell[std::size_t(slot)] != cell) ++slot;
    if (slot == out.count) {
      out.cell[std::size_t(slot)] = cell;
      out.weight[std::size_t(slot)] = 0.0;
      ++out.count;
    }
    out.weight[std::size_t(slot)] += w;
  }
  return out;
}

void Deposition::weights(const Eigen::Vector3d& x, std::vector<CellWeight>& out) const {
  out.clear();
  append_weights(x, out);
}

void Deposition::append_weights(const Eigen::Vector3d& x, std::vector<CellWeight>& out) const {
  const AxisWeights wx = axis_weights(0, x[0]), wy = axis_weights(1, x[1]),
                    wz = axis_weights(2, x[2]);
  for (int c = 0; c < wz.count; ++c)
    for (int b = 0; b < wy.count; ++b) {
      const double fyz = wz.weight[std::size_t(c)] * wy.weight[std::size_t(b)];
      for (int a = 0; a < wx.count; ++a)
        out.push_back(
            {grid_.cell(wx.cell[std::size_t(a)], wy.cell[std::size_t(b)], wz.cell[std::size_t(c)]),
             fyz * wx.weight[std::size_t(a)]});
    }
}

}  // namespace fingering::coupling
