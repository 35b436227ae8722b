// Bulk solid fraction, pressure profile and pressure at a height.
#include "fingering/coarsegrain/analysis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "fingering/core/error.hpp"
#include "fingering/testing/input_error.hpp"
#include "test_util.hpp"

namespace fingering::coarsegrain {
namespace {

TEST(Analysis, BulkSolidFractionOfAPartlyFilledBox) {
  // 30 layers of a simple cubic packing (phi = pi/6) in a box twice as high: the free surface is
  // at the top of the packing, 30 mm.
  const double d = 1e-3;
  particles::Snapshot s = test::simple_cubic(40, 6, 30, d, 2500.0);
  s.box.hi[2] = 60 * d;
  Options o;
  o.kernel = KernelType::kLucy;
  o.width_m = 2.5 * d;
  o.grid.axes = {true, false, true};
  o.grid.spacing_m = {0.5 * d, 0.0, 0.25 * d};
  const Fields f = coarse_grain(s, nullptr, o);
  BulkOptions b;
  b.wall_margin_m = {5e-3, 0.0, 5e-3};
  b.surface_margin_m = 5e-3;
  const BulkSolidFraction bulk = solid_fraction_bulk(f, b);
  EXPECT_NEAR(bulk.mean, std::numbers::pi / 6.0, 0.005);
  EXPECT_LT(bulk.stddev, 0.005);
  // The profile falls from pi/6 to 0 symmetrically about the packing's top over the kernel width.
  EXPECT_NEAR(bulk.free_surface_m, 30 * d, 0.1 * d);
  EXPECT_NEAR(bulk.z_lo_m, 5e-3, 1e-12);
  EXPECT_NEAR(bulk.z_hi_m, bulk.free_surface_m - 5e-3, 1e-12);
  // 30 x-columns (40 mm less 2 x 5 mm at 0.5 mm) times 80 heights (5 to 25 mm at 0.25 mm).
  EXPECT_EQ(bulk.points, 60u * 80u);
  // The same from a 1D profile.
  o.grid.axes = {false, false, true};
  const BulkSolidFraction bulk1 = solid_fraction_bulk(coarse_grain(s, nullptr, o), b);
  EXPECT_NEAR(bulk1.mean, std::numbers::pi / 6.0, 0.005);
  EXPECT_NEAR(bulk1.free_surface_m, bulk.free_surface_m, 1e-6);
  // Margins that leave nothing are an error, not a NaN.
  b.surface_margin_m = 40e-3;
  EXPECT_INPUT_ERROR(
      solid_fraction_bulk(f, b),
      "bulk solid fraction: no grid point is left between z = 5 mm and -10.0001 mm (free surface "
      "at 29.9999 mm) after the margins of 5 mm above the floor and 40 mm below the free surface: "
      "the bed is too shallow for a bulk value");
}

TEST(Analysis, ProfilesNeedAZAxis) {
  particles::Snapshot s = test::simple_cubic(4, 4, 4, 1e-3, 2500.0);
  Options o;
  o.grid.axes = {true, false, false};
  o.grid.cells = {8, 1, 1};
  const Fields f = coarse_grain(s, nullptr, o);
  try {
    pressure_profile(f);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "height profile: needs a grid with a z axis (z, xz, yz or xyz), got 'x'");
  }
  EXPECT_INPUT_ERROR(solid_fraction_bulk(f),
                     "bulk solid fraction: needs a grid with a z axis (z, xz, yz or xyz), got 'x'");
}

TEST(Analysis, PressureAtHeightInterpolatesAndAverages) {
  // A hand-made pressure field on an x-z grid: P = 100 + 10 * ix + 1000 * z/m.
  particles::Snapshot s = test::simple_cubic(4, 4, 4, 1e-3, 2500.0);
  Options o;
  o.grid.axes = {true, false, true};
  o.grid.cells = {4, 1, 8};
  Fields f = coarse_grain(s, nullptr, o);
  for (int iz = 0; iz < 8; ++iz)
    for (int ix = 0; ix < 4; ++ix)
      f.pressure_pa[static_cast<Eigen::Index>(f.grid.index(ix, 0, iz))] =
          100.0 + 10.0 * ix + 1000.0 * f.grid.coordinate_m[2][iz];
  const HeightProfile p = pressure_profile(f);
  ASSERT_EQ(p.z_m.size(), 8);
  EXPECT_NEAR(p.value[3], 115.0 + 1000.0 * p.z_m[3], 1e-12);
  EXPECT_NEAR(pressure_at_height(f, 2.1e-3), 115.0 + 2.1, 1e-9);
  try {
    pressure_at_height(f, 4e-3);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(
        e.what(),
        "pressure at height: z = 4 mm is outside the coarse-graining grid (0.25 mm to 3.75 mm)");
  }
}

}  // namespace
}  // namespace fingering::coarsegrain
