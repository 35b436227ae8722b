// The basis test on constructed interfaces: box modes with random phases (the odd/even pattern
// in the wall basis), wall modes with odd members (leakage in the box basis), interfaces that
// are both (even wall modes), pure noise, and the frame choice of the history overload.
#include "fingering/spectral/basis_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace fingering::spectral {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kL = 0.2;  // box width, m

// Column centres of 800 px over L with 10 px cut next to each wall (as images does).
std::vector<double> columns() {
  std::vector<double> x;
  for (int i = 10; i < 790; ++i) x.push_back((i + 0.5) * kL / 800.0);
  return x;
}

struct Mode {
  double m;  // box mode number m (k = m / L), or wall mode number j (k = j / 2L)
  double a;  // amplitude, m
  double phase;
  bool wall;
};

std::vector<double> profile(const std::vector<double>& x,
                            const std::vector<Mode>& modes,
                            double noise_m,
                            unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, noise_m);
  std::vector<double> z(x.size(), 0.08);
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (const Mode& md : modes) {
      z[i] += md.wall ? md.a * std::cos(kPi * md.m * x[i] / kL)
                      : md.a * std::cos(2.0 * kPi * md.m * x[i] / kL + md.phase);
    }
    z[i] += g(rng);
  }
  return z;
}

// Box modes 2..6 with phases away from 0 and pi (a sine part), a few mm each, 0.3 mm noise.
std::vector<Mode> periodic_modes() {
  return {{2, 2e-3, 1.0, false},
          {3, 6e-3, 2.2, false},
          {4, 3e-3, 4.0, false},
          {5, 1.5e-3, 5.1, false},
          {6, 1e-3, 0.7, false}};
}

// Wall modes 3..9 (odd ones included): a bed between side walls.
std::vector<Mode> wall_modes() {
  return {{3, 2e-3, 0, true},
          {4, -3e-3, 0, true},
          {5, 5e-3, 0, true},
          {6, 2e-3, 0, true},
          {7, -4e-3, 0, true},
          {9, 1e-3, 0, true}};
}

TEST(BasisCheck, PeriodicInterfaceInTheWallBasisIsFlagged) {
  const std::vector<double> x = columns();
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const BasisCheck c =
        check_basis_profile(x, profile(x, periodic_modes(), 3e-4, seed), kL, Basis::kWallModes);
    ASSERT_TRUE(c.decided) << seed;
    EXPECT_EQ(c.fits, Basis::kBoxModes) << seed;
    EXPECT_TRUE(c.mismatch) << seed;
    // The box fit reaches the noise at the highest box mode present, the wall fit does not.
    EXPECT_EQ(c.modes, 6) << seed;
    EXPECT_NEAR(c.box_rms_m, 3e-4, 3e-5) << seed;
    // The wall fit's excess over the floor is the sine parts' leakage beyond w12 (mode 6's
    // 0.64 mm sine part puts 0.4 mm into w13): over twice the box fit's.
    const double f2 = c.floor_rms_m * c.floor_rms_m;
    EXPECT_GT(c.wall_rms_m * c.wall_rms_m - f2, 2.0 * (c.box_rms_m * c.box_rms_m - f2)) << seed;
    EXPECT_GT(c.wall_rms_m, 1.1 * c.box_rms_m) << seed;
    EXPECT_NE(c.message.find("periodic"), std::string::npos) << c.message;
    // The same profile analysed in its own basis: nothing to say.
    const BasisCheck own =
        check_basis_profile(x, profile(x, periodic_modes(), 3e-4, seed), kL, Basis::kBoxModes);
    EXPECT_FALSE(own.mismatch) << seed;
    EXPECT_TRUE(own.message.empty());
  }
}

TEST(BasisCheck, WallInterfaceInTheBoxBasisIsFlagged) {
  const std::vector<double> x = columns();
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const std::vector<double> z = profile(x, wall_modes(), 3e-4, seed);
    const BasisCheck c = check_basis_profile(x, z, kL, Basis::kBoxModes);
    ASSERT_TRUE(c.decided) << seed;
    EXPECT_EQ(c.fits, Basis::kWallModes) << seed;
    EXPECT_TRUE(c.mismatch) << seed;
    EXPECT_EQ(c.modes, 5) << seed;  // wall mode 9 needs 2M >= 9
    EXPECT_NEAR(c.wall_rms_m, 3e-4, 3e-5) << seed;
    EXPECT_NE(c.message.find("side-wall"), std::string::npos) << c.message;
    EXPECT_FALSE(check_basis_profile(x, z, kL, Basis::kWallModes).mismatch) << seed;
  }
}

TEST(BasisCheck, EvenWallModesAreBothAndPureNoiseIsNeither) {
  const std::vector<double> x = columns();
  // Even wall modes j = 2m are the box modes' cosines: either basis is right.
  const std::vector<Mode> even = {{4, 3e-3, 0, true}, {6, -5e-3, 0, true}, {10, 2e-3, 0, true}};
  const std::vector<double> z = profile(x, even, 3e-4, 7);
  EXPECT_FALSE(check_basis_profile(x, z, kL, Basis::kWallModes).mismatch);
  EXPECT_FALSE(check_basis_profile(x, z, kL, Basis::kBoxModes).mismatch);
  // Noise alone: no signal above the floor, undecided.
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const std::vector<double> n = profile(x, {}, 3e-4, seed);
    const BasisCheck w = check_basis_profile(x, n, kL, Basis::kWallModes);
    EXPECT_FALSE(w.decided) << seed;
    EXPECT_FALSE(w.mismatch) << seed;
  }
  // Too few samples: undecided, no throw.
  EXPECT_FALSE(check_basis_profile({0.01, 0.02}, {0.0, 1.0}, kL, Basis::kWallModes).decided);
}

TEST(BasisCheck, HistoryTestsTheFrameWithTheMostSignalAndSkipsInvalidColumns) {
  InterfaceHistory h;
  h.box_width_m = kL;
  h.x_m = columns();
  h.time_s = {0.0, 1.0, 2.0};
  const std::size_t n = h.x_m.size();
  // Frame 0: noise; frame 1: the periodic interface (largest variance); frame 2: a tenth of it.
  std::vector<Mode> small = periodic_modes();
  for (Mode& m : small) m.a *= 0.1;
  for (const auto& z : {profile(h.x_m, {}, 3e-4, 1),
                        profile(h.x_m, periodic_modes(), 3e-4, 2),
                        profile(h.x_m, small, 3e-4, 3)}) {
    h.z_m.insert(h.z_m.end(), z.begin(), z.end());
  }
  // Invalid columns in frame 1 hold garbage that would ruin either fit if used.
  h.valid.assign(3 * n, 1);
  for (std::size_t i = 100; i < 140; ++i) {
    h.valid[n + i] = 0;
    h.z_m[n + i] = 1.0;
  }
  const BasisCheck c = check_basis(h, Basis::kWallModes);
  EXPECT_EQ(c.frame, 1u);
  ASSERT_TRUE(c.decided);
  EXPECT_TRUE(c.mismatch);
  EXPECT_EQ(c.fits, Basis::kBoxModes);
  // A last frame clamped at the region's edge (a step no basis fits) has the most variance; it
  // lies after the edge time, so frame 1 is still the one tested.
  for (std::size_t i = 0; i < n; ++i) h.z_m[2 * n + i] = i < n / 2 ? 0.0 : 0.16;
  EXPECT_EQ(check_basis(h, Basis::kWallModes).frame, 2u);
  const BasisCheck before = check_basis(h, Basis::kWallModes, 1.5);
  EXPECT_EQ(before.frame, 1u);
  EXPECT_TRUE(before.mismatch);
  // An edge time before every frame: all frames count.
  EXPECT_EQ(check_basis(h, Basis::kWallModes, -1.0).frame, 2u);
}

}  // namespace
}  // namespace fingering::spectral
