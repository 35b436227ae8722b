// The grid of a coarse-grained field: axes, cells, region (coarse_grain.hpp).
#include <cmath>
#include <string>

#include "fingering/coarsegrain/coarse_grain.hpp"
#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/core/units.hpp"
#include "prepared.hpp"

namespace fingering::coarsegrain {

namespace detail {

std::string mm(double v_m) { return number_text(units::m_to_mm(v_m)) + " mm"; }

}  // namespace detail

namespace {

using detail::kAxisName;
using detail::mm;
constexpr double kFieldBytesPerPoint = 48.0 * sizeof(double);  // see make_grid

}  // namespace

AxisMask parse_axes(std::string_view text, std::string_view what) {
  if (text == "o") return {false, false, false};
  AxisMask axes{false, false, false};
  int last = -1;
  for (char ch : text) {
    const int a = ch == 'x' ? 0 : ch == 'y' ? 1 : ch == 'z' ? 2 : -1;
    if (a < 0 || a <= last)
      throw InputError(
          std::string(what) +
          ": expected grid axes as x, y, z in that order (z, xz, xyz, ...) or o, got '" +
          std::string(text) + "'");
    axes[static_cast<std::size_t>(a)] = true;
    last = a;
  }
  if (last < 0)
    throw InputError(std::string(what) + ": expected grid axes (z, xz, xyz, ...) or o, got ''");
  return axes;
}

std::string to_string(const AxisMask& axes) {
  std::string s;
  for (std::size_t a = 0; a < 3; ++a)
    if (axes[a]) s += kAxisName[a];
  return s.empty() ? "o" : s;
}

bool Grid::operator==(const Grid& o) const {
  if (axes != o.axes || n != o.n || region.lo != o.region.lo || region.hi != o.region.hi)
    return false;
  return spacing_m == o.spacing_m;
}

Grid make_grid(const GridOptions& options, const particles::Box& box) {
  Grid g;
  g.axes = options.axes;
  g.region = options.region.value_or(box);
  for (std::size_t a = 0; a < 3; ++a) {
    const double lo = g.region.lo[static_cast<Eigen::Index>(a)];
    const double hi = g.region.hi[static_cast<Eigen::Index>(a)];
    const double extent = hi - lo;
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(extent > 0.0))
      throw InputError(std::string("coarse-graining region: expected lo < hi along ") +
                       kAxisName[a] + ", got [" + number_text(lo) + ", " + number_text(hi) +
                       "] m (an empty box? set GridOptions::region)");
    if (!g.axes[a]) {
      g.n[a] = 1;
      g.spacing_m[a] = extent;
      continue;
    }
    int cells = options.cells[a];
    const double spacing = options.spacing_m[a];
    if (spacing != 0.0) {
      if (!std::isfinite(spacing) || spacing < 0.0)
        throw InputError(std::string("coarse-graining grid spacing along ") + kAxisName[a] +
                         ": expected a spacing > 0 m (or 0 to use the cell count), got " +
                         number_text(spacing));
      const double count = std::round(extent / spacing);
      if (count > 1e7)
        throw InputError(std::string("coarse-graining grid spacing along ") + kAxisName[a] + " " +
                         mm(spacing) + " gives more than 1e7 cells over " + mm(extent));
      cells = std::max(1, static_cast<int>(count));
    }
    if (cells < 1 || cells > 10000000)
      throw InputError(std::string("coarse-graining grid cells along ") + kAxisName[a] +
                       ": expected 1 to 1e7, got " + std::to_string(cells));
    g.n[a] = cells;
    g.spacing_m[a] = extent / cells;
    g.coordinate_m[a].resize(cells);
    for (int i = 0; i < cells; ++i) g.coordinate_m[a][i] = lo + (i + 0.5) * g.spacing_m[a];
  }
  const double points = static_cast<double>(g.n[0]) * g.n[1] * g.n[2];
  const std::string shape =
      std::to_string(g.n[0]) + " x " + std::to_string(g.n[1]) + " x " + std::to_string(g.n[2]);
  if (points > 2e8)
    throw InputError("coarse-graining grid: " + shape +
                     " points is more than 2e8; use a coarser spacing");
  // Fields holds ~48 doubles per point (scalars, per-type fractions, 2 vectors, 4 tensors);
  // the threads own disjoint slabs of it, so that is all a grid costs.
  require_memory_budget(points * kFieldBytesPerPoint,
                        default_memory_limit_bytes(),
                        "coarse-graining grid of " + shape + " points",
                        "use a coarser grid spacing");
  return g;
}

}  // namespace fingering::coarsegrain
