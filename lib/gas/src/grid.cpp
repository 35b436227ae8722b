#include "fingering/gas/grid.hpp"

#include <cmath>
#include <sstream>

#include "fingering/core/error.hpp"

namespace fingering::gas {

Grid make_grid(const Eigen::Vector3d& extent_m, double cell_size_m, bool periodic_x) {
  if (!std::isfinite(cell_size_m) || cell_size_m <= 0.0) {
    std::ostringstream msg;
    msg << "gas.cell_size_m = " << cell_size_m << ": expected a finite cell size > 0 m";
    throw InputError(msg.str());
  }
  Grid grid;
  grid.periodic_x = periodic_x;
  grid.spacing_m = Eigen::Vector3d::Constant(cell_size_m);
  static const char* const kNames[3] = {
      "container.width_m", "container.depth_m", "container.height_m"};
  for (int a = 0; a < 3; ++a) {
    const double ratio = extent_m[a] / cell_size_m;
    const double cells = std::round(ratio);
    if (!std::isfinite(ratio) || cells < 1.0 || std::abs(ratio - cells) > 1e-9 * cells) {
      std::ostringstream msg;
      msg << "gas.cell_size_m = " << cell_size_m << " m does not divide " << kNames[a] << " = "
          << extent_m[a] << " m (" << ratio
          << " cells); expected a cell size that fits a whole number of times";
      throw InputError(msg.str());
    }
    grid.n[std::size_t(a)] = static_cast<int>(cells);
  }
  return grid;
}

}  // namespace fingering::gas
