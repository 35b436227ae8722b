#pragma once
// z(x, t): the interface height over the bed at every analysed time, the one data structure both
// front ends (images, particle dumps) hand to the shared analysis. SI units.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace fingering {

struct InterfaceHistory {
  double box_width_m = 0;  ///< wall-to-wall width L_box (or the period for periodic x)
  /// x is periodic (a DEM box periodic in x): modes k = m / L_box. Otherwise side walls bound
  /// the bed (images always): cosine modes k = m / (2 L_box). Picks the default spectrum basis.
  bool periodic_x = false;
  std::vector<double> x_m;          ///< sample positions from the left wall, increasing (N)
  std::vector<double> time_s;       ///< analysed times, increasing (T)
  std::vector<double> z_m;          ///< heights above the bottom, T x N row-major
  std::vector<std::uint8_t> valid;  ///< 1 where the column had an interface, T x N (empty = all)

  std::size_t frames() const { return time_s.size(); }
  std::size_t columns() const { return x_m.size(); }
  const double* row(std::size_t t) const { return z_m.data() + t * x_m.size(); }
  bool is_valid(std::size_t t, std::size_t i) const {
    return valid.empty() || valid[t * x_m.size() + i] != 0;
  }
};

}  // namespace fingering
