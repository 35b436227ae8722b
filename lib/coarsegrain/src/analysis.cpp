#include "fingering/coarsegrain/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "fingering/core/error.hpp"
#include "fingering/core/units.hpp"

namespace fingering::coarsegrain {

namespace {

std::string mm(double v_m) {
  std::ostringstream os;
  os.precision(6);
  os << units::m_to_mm(v_m) << " mm";
  return os.str();
}

void require_z(const Grid& grid, const char* what) {
  if (!grid.axes[2])
    throw InputError(std::string(what) + ": needs a grid with a z axis (z, xz, yz or xyz), got '" +
                     to_string(grid.axes) + "'");
}

}  // namespace

HeightProfile profile_z(const Grid& grid, const ScalarField& field) {
  require_z(grid, "height profile");
  if (static_cast<std::size_t>(field.size()) != grid.size())
    throw InputError("height profile: field has " + std::to_string(field.size()) +
                     " values for a grid of " + std::to_string(grid.size()) + " points");
  HeightProfile p;
  p.z_m = grid.coordinate_m[2];
  p.value = Eigen::VectorXd::Zero(grid.n[2]);
  const double per_layer = static_cast<double>(grid.n[0]) * grid.n[1];
  for (int iz = 0; iz < grid.n[2]; ++iz) {
    double sum = 0.0;
    for (int iy = 0; iy < grid.n[1]; ++iy)
      for (int ix = 0; ix < grid.n[0]; ++ix)
        sum += field[static_cast<Eigen::Index>(grid.index(ix, iy, iz))];
    p.value[iz] = sum / per_layer;
  }
  return p;
}

HeightProfile pressure_profile(const Fields& fields) {
  return profile_z(fields.grid, fields.pressure_pa);
}

double pressure_at_height(const Fields& fields, double z_m) {
  const HeightProfile p = pressure_profile(fields);
  const Eigen::Index n = p.z_m.size();
  if (!std::isfinite(z_m) || z_m < p.z_m[0] || z_m > p.z_m[n - 1])
    throw InputError("pressure at height: z = " + mm(z_m) +
                     " is outside the coarse-graining grid (" + mm(p.z_m[0]) + " to " +
                     mm(p.z_m[n - 1]) + ")");
  if (n == 1) return p.value[0];
  const double h = fields.grid.spacing_m[2];
  const double f = std::clamp((z_m - p.z_m[0]) / h, 0.0, static_cast<double>(n - 1));
  const auto i = std::min(static_cast<Eigen::Index>(f), n - 2);
  const double t = f - static_cast<double>(i);
  return (1.0 - t) * p.value[i] + t * p.value[i + 1];
}

BulkSolidFraction solid_fraction_bulk(const Fields& fields, const BulkOptions& options) {
  const Grid& g = fields.grid;
  require_z(g, "bulk solid fraction");
  for (double m : options.wall_margin_m)
    if (!std::isfinite(m) || m < 0.0)
      throw InputError("bulk solid fraction: wall margins must be >= 0 m");
  if (!std::isfinite(options.surface_margin_m) || options.surface_margin_m < 0.0)
    throw InputError("bulk solid fraction: the surface margin must be >= 0 m");
  if (!(options.surface_threshold > 0.0 && options.surface_threshold < 1.0))
    throw InputError("bulk solid fraction: the surface threshold must lie in (0, 1)");

  // Free surface from the phi(z) profile: the highest crossing of threshold * max.
  const HeightProfile phi_z = profile_z(g, fields.solid_fraction);
  const Eigen::Index nz = phi_z.z_m.size();
  const double level = options.surface_threshold * phi_z.value.maxCoeff();
  BulkSolidFraction out;
  out.free_surface_m = g.region.hi[2];
  for (Eigen::Index i = nz - 1; i >= 0; --i) {
    if (phi_z.value[i] >= level && level > 0.0) {
      if (i < nz - 1) {
        const double a = phi_z.value[i], b = phi_z.value[i + 1];
        out.free_surface_m =
            phi_z.z_m[i] + (a - level) / (a - b) * (phi_z.z_m[i + 1] - phi_z.z_m[i]);
      }
      break;
    }
  }
  out.z_lo_m = g.region.lo[2] + options.wall_margin_m[2];
  out.z_hi_m = out.free_surface_m - options.surface_margin_m;

  double sum = 0.0, sum2 = 0.0;
  std::size_t count = 0;
  for (int iz = 0; iz < g.n[2]; ++iz) {
    const double z = g.coordinate_m[2][iz];
    if (z < out.z_lo_m || z > out.z_hi_m) continue;
    for (int iy = 0; iy < g.n[1]; ++iy) {
      if (g.axes[1]) {
        const double y = g.coordinate_m[1][iy];
        if (y < g.region.lo[1] + options.wall_margin_m[1] ||
            y > g.region.hi[1] - options.wall_margin_m[1])
          continue;
      }
      for (int ix = 0; ix < g.n[0]; ++ix) {
        if (g.axes[0]) {
          const double x = g.coordinate_m[0][ix];
          if (x < g.region.lo[0] + options.wall_margin_m[0] ||
              x > g.region.hi[0] - options.wall_margin_m[0])
            continue;
        }
        const double v = fields.solid_fraction[static_cast<Eigen::Index>(g.index(ix, iy, iz))];
        sum += v;
        sum2 += v * v;
        ++count;
      }
    }
  }
  if (count == 0)
    throw InputError("bulk solid fraction: no grid point is left between z = " + mm(out.z_lo_m) +
                     " and " + mm(out.z_hi_m) + " (free surface at " + mm(out.free_surface_m) +
                     ") after the margins of " + mm(options.wall_margin_m[2]) +
                     " above the floor and " + mm(options.surface_margin_m) +
                     " below the free surface: the bed is too shallow for a bulk value");
  out.points = count;
  out.mean = sum / static_cast<double>(count);
  out.stddev = std::sqrt(std::max(0.0, sum2 / static_cast<double>(count) - out.mean * out.mean));
  return out;
}

double pressure_at_interface(const Fields& map,
                             const std::vector<double>& x_m,
                             const std::vector<double>& z_m) {
  const Grid& g = map.grid;
  if (!g.axes[0] || !g.axes[2]) {
    throw InputError("pressure at the interface: needs an x-z map, got grid '" + to_string(g.axes) +
                     "'");
  }
  if (x_m.size() != z_m.size()) {
    throw InputError("pressure at the interface: " + std::to_string(x_m.size()) +
                     " column positions for " + std::to_string(z_m.size()) + " heights");
  }
  const auto& xc = g.coordinate_m[0];
  const auto& zc = g.coordinate_m[2];
  if (xc.size() < 2 || zc.size() < 2 || x_m.empty()) return 0.0;
  // Cell i with c(i) <= v < c(i+1) and the weight of c(i+1); clamped at both ends.
  auto locate = [](const Eigen::VectorXd& c, double v, Eigen::Index& i, double& w) {
    const Eigen::Index n = c.size();
    if (v <= c(0)) {
      i = 0;
      w = 0;
      return;
    }
    if (v >= c(n - 1)) {
      i = n - 2;
      w = 1;
      return;
    }
    i = 0;
    while (i + 1 < n - 1 && c(i + 1) < v) ++i;
    w = (v - c(i)) / (c(i + 1) - c(i));
  };
  auto P = [&](Eigen::Index a, Eigen::Index b) {
    return map.pressure_pa(
        static_cast<Eigen::Index>(g.index(static_cast<int>(a), 0, static_cast<int>(b))));
  };
  double sum = 0;
  for (std::size_t j = 0; j < x_m.size(); ++j) {
    Eigen::Index ix, iz;
    double wx, wz;
    locate(xc, x_m[j] + g.region.lo.x(), ix, wx);
    locate(zc, z_m[j] + g.region.lo.z(), iz, wz);
    sum += (1 - wx) * (1 - wz) * P(ix, iz) + wx * (1 - wz) * P(ix + 1, iz) +
           (1 - wx) * wz * P(ix, iz + 1) + wx * wz * P(ix + 1, iz + 1);
  }
  return sum / static_cast<double>(x_m.size());
}

}  // namespace fingering::coarsegrain
