// The basis test of basis_check.hpp: equal-size wall and box least-squares fits of one profile.
#include "fingering/spectral/basis_check.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace fingering::spectral {
namespace {

// Residual rms of the least-squares fit of z by the mean plus 2M functions of one basis, per
// degree of freedom (rss / (n - 2M - 1)), so pure noise gives the same value at every M.
double residual_rms(
    const std::vector<double>& x, const Eigen::VectorXd& z, double width, int modes, bool wall) {
  const auto rows = static_cast<Eigen::Index>(x.size());
  Eigen::MatrixXd design(rows, 2 * modes + 1);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const double u = std::numbers::pi * x[static_cast<std::size_t>(r)] / width;
    design(r, 0) = 1.0;
    for (int j = 1; j <= 2 * modes; ++j) {
      if (wall) {
        design(r, j) = std::cos(j * u);
      } else {
        const int m = (j + 1) / 2;  // cos, sin of 2 pi m x / L
        design(r, j) = j % 2 == 1 ? std::cos(2.0 * m * u) : std::sin(2.0 * m * u);
      }
    }
  }
  const Eigen::VectorXd c = design.colPivHouseholderQr().solve(z);
  return std::sqrt((z - design * c).squaredNorm() / static_cast<double>(rows - design.cols()));
}

std::string mm(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g mm", m * 1e3);
  return buf;
}

}  // namespace

BasisCheck check_basis_profile(const std::vector<double>& x_m,
                               const std::vector<double>& z_m,
                               double box_width_m,
                               Basis used) {
  BasisCheck out;
  const std::size_t n = std::min(x_m.size(), z_m.size());
  // 8 samples per function at the highest M keeps both fits well determined on cropped columns;
  // 40 box modes (k = 40 / L) is beyond any mode that grows in the linear regime.
  const int top = std::min<int>(40, static_cast<int>((n > 0 ? n - 1 : 0) / 16));
  if (top < 2 || !(box_width_m > 0.0)) return out;
  const std::vector<double> x(x_m.begin(), x_m.begin() + static_cast<long>(n));
  Eigen::VectorXd z(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) z(static_cast<Eigen::Index>(i)) = z_m[i];
  const double variance = (z.array() - z.mean()).square().mean();

  const double floor_sq = std::pow(std::min(residual_rms(x, z, box_width_m, top, true),
                                            residual_rms(x, z, box_width_m, top, false)),
                                   2);
  out.floor_rms_m = std::sqrt(floor_sq);
  // Too little signal above the floor to tell one leakage from the other.
  if (!(variance > 10.0 * floor_sq)) return out;
  for (int m = 1; m <= top; ++m) {
    const double w = residual_rms(x, z, box_width_m, m, true);
    const double b = residual_rms(x, z, box_width_m, m, false);
    // "At the floor": within 1.5 of its variance, since a grain-scale roughness of an extracted
    // interface falls only slowly with M beyond the modes that carry the signal (808 x 640 px
    // frames of box modes: 1.19 mm at M = 6, 1.09 mm at 15, floor 0.98 mm).
    if (std::min(w, b) * std::min(w, b) > 1.5 * floor_sq) continue;
    out.decided = true;
    out.modes = m;
    out.wall_rms_m = w;
    out.box_rms_m = b;
    const double excess_w = w * w - floor_sq;
    const double excess_b = b * b - floor_sq;
    // Both residuals hold the same noise but for its projection on 2M different functions:
    // their difference scatters by about floor^2 sqrt(8M) / n, far less than either residual.
    // Ten of that is significant; the factor 2 below keeps out shapes that fit neither basis.
    const double significant = floor_sq * 10.0 * std::sqrt(8.0 * m) / static_cast<double>(n);
    if (excess_w > significant && excess_w > 2.0 * std::max(excess_b, 0.0)) {
      out.fits = Basis::kBoxModes;
    } else if (excess_b > significant && excess_b > 2.0 * std::max(excess_w, 0.0)) {
      out.fits = Basis::kWallModes;
    } else {
      out.fits = used;  // both fit alike (e.g. even wall modes only): nothing to say
    }
    break;
  }
  const bool used_box = used == Basis::kBoxModes;
  const bool fits_box = out.fits == Basis::kBoxModes;
  out.mismatch = out.decided && used_box != fits_box;
  if (out.mismatch) {
    out.message =
        fits_box ? "the interface looks periodic in x (the odd/even pattern of box modes in the "
                   "wall basis): box modes up to k = " +
                       std::to_string(out.modes) + "/L fit it to " + mm(out.box_rms_m) +
                       " rms where wall modes leave " + mm(out.wall_rms_m) + " (noise floor " +
                       mm(out.floor_rms_m) + ")"
                 : "the interface looks like side-wall modes (odd wall modes have no period "
                   "that fits the box): wall modes up to k = " +
                       std::to_string(out.modes) + "/L fit it to " + mm(out.wall_rms_m) +
                       " rms where box modes leave " + mm(out.box_rms_m) + " (noise floor " +
                       mm(out.floor_rms_m) + ")";
  }
  return out;
}

BasisCheck check_basis(const InterfaceHistory& history, Basis used, std::optional<double> until_s) {
  BasisCheck best;
  const std::size_t cols = history.columns();
  if (cols == 0) return best;
  // The frame with the most signal: the largest variance over its valid columns.
  double best_var = -1.0;
  std::size_t frame = 0;
  const bool any_before = until_s && !history.time_s.empty() && history.time_s[0] < *until_s;
  for (std::size_t t = 0; t < history.frames(); ++t) {
    if (any_before && !(history.time_s[t] < *until_s)) continue;
    const double* z = history.row(t);
    double s = 0.0, s2 = 0.0;
    std::size_t k = 0;
    for (std::size_t i = 0; i < cols; ++i) {
      if (!history.is_valid(t, i) || !std::isfinite(z[i])) continue;
      s += z[i];
      s2 += z[i] * z[i];
      ++k;
    }
    if (k < 8) continue;
    const double var =
        s2 / static_cast<double>(k) - (s / static_cast<double>(k)) * (s / static_cast<double>(k));
    if (var > best_var) {
      best_var = var;
      frame = t;
    }
  }
  if (best_var < 0.0) return best;
  std::vector<double> x, z;
  const double* row = history.row(frame);
  for (std::size_t i = 0; i < cols; ++i) {
    if (!history.is_valid(frame, i) || !std::isfinite(row[i])) continue;
    x.push_back(history.x_m[i]);
    z.push_back(row[i]);
  }
  best = check_basis_profile(x, z, history.box_width_m, used);
  best.frame = frame;
  return best;
}

}  // namespace fingering::spectral
