#pragma once
// What the rest of the toolkit takes from the coarse-grained fields: the pressure profile P(z)
// (the paper's Appendix D, Fig. D1), the pressure at the interface height for the yield parameter
// (Eqs. 17-18: tau_y = mu_s P(z = 100 mm)), and the bulk solid fraction phi (the paper's
// phi = 0.6 +- 0.03 from coarse-graining, used in Eqs. 8-12).
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

#include "fingering/coarsegrain/coarse_grain.hpp"

namespace fingering::coarsegrain {

/// A field as a function of height: z_m are the grid's z cell centres, value the field averaged
/// over the grid's other axes (x for an x-z map, x and y for a 3D grid).
struct HeightProfile {
  Eigen::VectorXd z_m;
  Eigen::VectorXd value;
};

/// `field` (grid.size() values, e.g. fields.pressure_pa) averaged over every grid axis but z.
/// Throws InputError when the grid has no z axis or the field has the wrong size.
HeightProfile profile_z(const Grid& grid, const ScalarField& field);

/// P(z), Pa: the pressure averaged over x (and y) at each height.
HeightProfile pressure_profile(const Fields& fields);

/// P at height z_m (Pa), averaged over x (and y), linear between the grid's z points. Throws
/// InputError when z_m lies outside the first and last z cell centres.
double pressure_at_height(const Fields& fields, double z_m);

/// Mean over the interface columns of P (Pa) at the interface height, from an x-z map: for each
/// column x_m[j] (from the region's left face) the pressure at height z_m[j] (above the region's
/// bottom), bilinear between the map's cell centres and clamped to its edges. Eq. (17) takes
/// tau_y = mu_s P at the interface. Returns 0 for an empty column list or a map with fewer than
/// two points along x or z. Throws InputError when the map has no x or no z axis or x and z
/// differ in length.
double pressure_at_interface(const Fields& map,
                             const std::vector<double>& x_m,
                             const std::vector<double>& z_m);

struct BulkOptions {
  /// Distance kept from the region's faces along each grid axis (x, y, z), m: side walls, and the
  /// floor along z. The default keeps 10 mm (~6-9 particle diameters in the paper's beds) from x
  /// walls and the floor, and nothing along y (the paper's bed is only 10 mm thick in y).
  std::array<double, 3> wall_margin_m{10e-3, 0.0, 10e-3};
  /// Distance kept below the free surface, m.
  double surface_margin_m = 10e-3;
  /// The free surface is the highest z where the z-profile of phi reaches this fraction of its
  /// maximum (linear between grid points); the region's top when phi never drops below it.
  double surface_threshold = 0.5;
};

struct BulkSolidFraction {
  double mean = 0.0;    ///< mean phi over the bulk points (the summary's solid_fraction_bulk)
  double stddev = 0.0;  ///< standard deviation of phi over those points
  double free_surface_m = 0.0;  ///< detected free-surface height, m
  double z_lo_m = 0.0;          ///< bulk z range used, m
  double z_hi_m = 0.0;
  std::size_t points = 0;  ///< grid points averaged
};

/// Mean solid fraction away from the walls and the free surface. Needs a z grid axis. Throws
/// InputError when the margins leave no grid point.
BulkSolidFraction solid_fraction_bulk(const Fields& fields, const BulkOptions& options = {});

}  // namespace fingering::coarsegrain
