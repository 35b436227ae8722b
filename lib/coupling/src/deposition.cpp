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
    msg << "void-fraction kernel width = " << options.width_m << " m: expected a finite width >= 0 (0: one cell)";
    throw InputError(msg.str());
  }
  const double w = options.width_m > 0.0 ? options.width_m : grid.spacing_m.maxCoeff();
  return coarsegrain::Kernel(options.kernel, w);
}

// 4-point Gauss-Legendre on [-1, 1]: exact for polynomials up to degree 7.
constexpr std::array<double, 4> kX = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                      0.8611363115940526};
constexpr std::array<double, 4> kW = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                      0.3478548451374538};

}  // namespace

Deposition::Deposition(const gas::Grid& grid, const DepositionOptions& options)
    : grid_(grid), kernel_(make_kernel(grid, options)) {
  for (int a = 0; a < 3; ++a) {
    const double L = grid.n[std::size_t(a)] * grid.spacing_m[a];
    if (!grid.periodic(a) && kernel_.support_m() > L) {
      std::ostringstream msg;
      msg << "void-fraction kernel support " << kernel_.support_m() << " m exceeds the gas domain (" << L
          << " m along axis " << "xyz"[a] << "); expected a kernel no wider than the container";
      throw InputError(msg.str());
    }
  }
}

std::vector<std::pair<int, double>> Deposition::axis_weights(int axis, double x) const {
  const int n = grid_.n[std::size_t(axis)];
  const double h = grid_.spacing_m[axis];
  const double L = n * h;
  const double R = kernel_.support_m();
  double s = x - grid_.lo[axis];
  if (grid_.periodic(axis)) {
    s = std::fmod(s, L);
    if (s < 0.0) s += L;
  } else {
    s = std::clamp(s, 0.0, L);
  }
  // int_a^b psi_1(t - s) dt, split at the centre so each piece is one polynomial.
  auto integral = [&](double a, double b) {
    double total = 0.0;
    const double lo = std::max(a - s, -R), hi = std::min(b - s, R);
    if (hi <= lo) return 0.0;
    const double cuts[3] = {lo, std::clamp(0.0, lo, hi), hi};
    for (int piece = 0; piece < 2; ++piece) {
      const double p0 = cuts[piece], p1 = cuts[piece + 1];
      if (p1 <= p0) continue;
      const double half = 0.5 * (p1 - p0), mid = 0.5 * (p0 + p1);
      for (std::size_t q = 0; q < 4; ++q) total += kW[q] * half * kernel_.reduced(1, std::abs(mid + half * kX[q]));
    }
    return total;
  };
  std::vector<std::pair<int, double>> out;
  const int first = static_cast<int>(std::floor((s - R) / h));
  const int last = static_cast<int>(std::floor((s + R) / h));
  for (int m = first; m <= last; ++m) {
    const double w = integral(m * h, (m + 1) * h);
    if (w == 0.0) continue;
    int cell = m;
    if (grid_.periodic(axis)) {
      cell = ((m % n) + n) % n;
    } else if (m < 0) {
      cell = -m - 1;  // mirror image across the low plane
    } else if (m >= n) {
      cell = 2 * n - 1 - m;  // mirror image across the high plane
    }
    auto it = std::find_if(out.begin(), out.end(), [&](const auto& p) { return p.first == cell; });
    if (it == out.end())
      out.emplace_back(cell, w);
    else
      it->second += w;
  }
  // The pieces integrate psi_1 exactly for polynomial kernels, so the sum is 1 to round-off;
  // dividing by it makes that exact for the Gaussian too (whose quadrature is not exact).
  double sum = 0.0;
  for (const auto& p : out) sum += p.second;
  for (auto& p : out) p.second /= sum;
  return out;
}

void Deposition::weights(const Eigen::Vector3d& x, std::vector<CellWeight>& out) const {
  out.clear();
  const auto wx = axis_weights(0, x[0]);
  const auto wy = axis_weights(1, x[1]);
  const auto wz = axis_weights(2, x[2]);
  for (const auto& [k, fz] : wz)
    for (const auto& [j, fy] : wy)
      for (const auto& [i, fx] : wx) out.push_back({grid_.cell(i, j, k), fx * fy * fz});
}

}  // namespace fingering::coupling
