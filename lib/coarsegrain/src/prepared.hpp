#pragma once
// Private to lib/coarsegrain: what the three steps of coarse_grain() hand each other.
//   prepare.cpp     a checked frame -> grid, layout, particles and branch items (Prepared)
//   accumulate.cpp  the kernel sums over them on the threads' grid slabs (Accum)
//   fields.cpp      the sums scaled and turned into velocity, stresses and pressure (Fields)
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "fingering/coarsegrain/coarse_grain.hpp"
#include "kernel_impl.hpp"

namespace fingering::coarsegrain::detail {

inline constexpr char kAxisName[3] = {'x', 'y', 'z'};

/// "1.5 mm", for messages.
std::string mm(double v_m);

/// Grid geometry as the loops use it.
struct Layout {
  std::array<int, 3> n{1, 1, 1};
  std::array<double, 3> lo{};
  std::array<double, 3> h{};
  std::array<bool, 3> grid{};
  std::array<bool, 3> wrap{};  ///< periodic grid axis: kernels wrap around
  bool any_wrap = false;
  std::array<double, 3> period{};  ///< box size
  const Grid* g = nullptr;

  /// Points along axis a whose coordinate lies within [xmin - R, xmax + R]; i0 > i1 if none.
  void range(std::size_t a, double xmin, double xmax, double R, int& i0, int& i1) const {
    if (!grid[a]) {
      i0 = i1 = 0;
      return;
    }
    const double f0 = std::ceil((xmin - R - lo[a]) / h[a] - 0.5);
    const double f1 = std::floor((xmax + R - lo[a]) / h[a] - 0.5);
    i0 = static_cast<int>(std::clamp(f0, 0.0, static_cast<double>(n[a])));
    i1 = static_cast<int>(std::clamp(f1, -1.0, static_cast<double>(n[a] - 1)));
  }
  double coord(std::size_t a, int i) const { return lo[a] + (i + 0.5) * h[a]; }
};

struct Particle {
  Eigen::Vector3d r;
  Eigen::Vector3d v;
  double m = 0.0;
  double volume = 0.0;
  int type_index = 0;
};

struct ContactItem {
  Eigen::Vector3d r0;  ///< start of the branch (particle i), m
  Eigen::Vector3d b;   ///< branch vector, m
  Eigen::Vector3d f;   ///< force on i, N, times the part of the branch inside the window
};

/// Everything the accumulation needs, built from one checked frame.
/// Not movable once filled: layout.g points at fields.grid.
struct Prepared {
  KernelParams k;
  KernelTables tables;
  Fields fields;  ///< metadata set; arrays filled by finish()
  Layout layout;
  double inv_avg = 1.0;  ///< 1 / extent of the averaged axes
  std::vector<int> types;
  std::vector<Particle> parts;
  std::vector<ContactItem> items;
  bool with_velocity = false;
};

/// Shared output buffers (unscaled sums); threads write disjoint grid slabs.
struct Accum {
  std::size_t n = 0;
  ScalarField density;
  ScalarField phi;
  std::vector<ScalarField> phi_type;
  VectorField momentum;
  Eigen::Array<double, Eigen::Dynamic, 6> vv;  ///< sum m v v psi (FieldPoint) or m v'v' psi
  TensorField contact;
};

/// The six independent components of a symmetric tensor, (a, b).
inline constexpr std::array<std::array<int, 2>, 6> kSym = {
    {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}}};

/// Options, grid, layout, particles and branch items of a frame checked by
/// particles::check_frame; throws InputError for what coarse-graining needs beyond its checks.
void prepare(const particles::Frame& frame, const Options& options, Prepared& P);

/// The kernel sums over P's particles and contacts, on up to options.threads threads.
Accum accumulate(const Prepared& P, const Options& options);

/// Scales the sums (moving the buffers into the result) and derives velocity, stresses and
/// pressure.
Fields finish(Prepared& P, Accum& acc, const Options& options);

}  // namespace fingering::coarsegrain::detail
