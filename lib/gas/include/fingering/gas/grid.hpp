#pragma once
// The Cartesian CFD grid of the gas, fixed to the container (docs/gas.md, "Grid and frame").
//
// Cells are boxes of spacing h_a along axis a, n_a per axis, filling [lo, lo + n h]. Cell
// (i, j, k) has flat index i + n_x (j + n_y k). The staggered (MAC) velocity of axis d lives on
// the faces normal to d: n_d + 1 faces along d (n_d when d is periodic), n_a along the others,
// flat index i + f_x (j + f_y k) with f the face counts of that axis. Face i_d = 0 lies at the
// low side of cell i_d (between cells i_d - 1 and i_d).
//
// Boundaries: x low/high are side walls (or periodic when periodic_x), y low/high are walls
// (front and back), z low is the gas inlet (the distributor), z high the fixed-pressure outlet.
#include <Eigen/Core>
#include <array>
#include <cstddef>

namespace fingering::gas {

struct Grid {
  std::array<int, 3> n{1, 1, 1};                        ///< cells per axis
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();         ///< corner, container frame, m
  Eigen::Vector3d spacing_m = Eigen::Vector3d::Ones();  ///< cell size per axis, m
  bool periodic_x = false;                              ///< no side walls in x

  bool periodic(int axis) const { return axis == 0 && periodic_x; }
  std::size_t cells() const { return std::size_t(n[0]) * std::size_t(n[1]) * std::size_t(n[2]); }
  std::size_t cell(int i, int j, int k) const {
    return std::size_t(i) +
           std::size_t(n[0]) * (std::size_t(j) + std::size_t(n[1]) * std::size_t(k));
  }
  double cell_volume_m3() const { return spacing_m[0] * spacing_m[1] * spacing_m[2]; }
  /// Area of a face normal to `axis`, m^2.
  double face_area_m2(int axis) const { return cell_volume_m3() / spacing_m[axis]; }
  /// Face counts per axis for the velocity component normal to `axis`.
  std::array<int, 3> face_counts(int axis) const {
    std::array<int, 3> f = n;
    if (!periodic(axis)) f[std::size_t(axis)] += 1;
    return f;
  }
  std::size_t faces(int axis) const {
    const auto f = face_counts(axis);
    return std::size_t(f[0]) * std::size_t(f[1]) * std::size_t(f[2]);
  }
  std::size_t face(int axis, int i, int j, int k) const {
    const auto f = face_counts(axis);
    return std::size_t(i) +
           std::size_t(f[0]) * (std::size_t(j) + std::size_t(f[1]) * std::size_t(k));
  }
  Eigen::Vector3d extent_m() const {
    return {n[0] * spacing_m[0], n[1] * spacing_m[1], n[2] * spacing_m[2]};
  }
  /// Centre of cell (i, j, k), m.
  Eigen::Vector3d cell_centre(int i, int j, int k) const {
    return lo + Eigen::Vector3d(
                    (i + 0.5) * spacing_m[0], (j + 0.5) * spacing_m[1], (k + 0.5) * spacing_m[2]);
  }
};

/// A grid of cubic cells of `cell_size_m` filling a container [0, extent] (container frame).
/// Throws InputError when the cell size is not finite and positive or does not divide every
/// extent (to 1e-9 relative): the walls, inlet and outlet must lie on cell faces.
Grid make_grid(const Eigen::Vector3d& extent_m, double cell_size_m, bool periodic_x);

}  // namespace fingering::gas
