// Kernel normalisation, marginals and segment integrals against independent numerical integration.
#include "fingering/coarsegrain/kernel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "fingering/core/error.hpp"
#include "fingering/testing/input_error.hpp"

namespace fingering::coarsegrain {
namespace {

constexpr double kPi = std::numbers::pi;
const KernelType kAll[] = {KernelType::kHeaviside, KernelType::kGaussian, KernelType::kLucy};

/// Composite midpoint rule of f on [a, b] with n cells (robust for the Heaviside jumps).
template <class F>
double midpoint(F&& f, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += f(a + (i + 0.5) * h);
  return sum * h;
}

class KernelByType : public ::testing::TestWithParam<KernelType> {};

TEST_P(KernelByType, ThreeDimensionalKernelHasUnitIntegral) {
  const Kernel k(GetParam(), 1.3e-3);
  const double R = k.support_m();
  // Radial integral 4 pi r^2 psi(r) dr.
  const double radial =
      midpoint([&](double r) { return 4.0 * kPi * r * r * k.value(r); }, 0.0, R, 200000);
  EXPECT_NEAR(radial, 1.0, 1e-6);
  // Independent of the radial form: a Cartesian sum over a cube around the centre.
  const int n = 120;
  const double h = 2.0 * R / n;
  double sum = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int l = 0; l < n; ++l) {
        const double x = -R + (i + 0.5) * h, y = -R + (j + 0.5) * h, z = -R + (l + 0.5) * h;
        sum += k.value(std::sqrt(x * x + y * y + z * z));
      }
  // Heaviside and the cut Gaussian jump at the support: the sum converges only like h there.
  const double tol = GetParam() == KernelType::kHeaviside  ? 3e-3
                     : GetParam() == KernelType::kGaussian ? 1e-4
                                                           : 1e-5;
  EXPECT_NEAR(sum * h * h * h, 1.0, tol);
  EXPECT_EQ(k.value(R * 1.0001), 0.0);
}

TEST_P(KernelByType, MarginalsHaveUnitIntegral) {
  const Kernel k(GetParam(), 0.8e-3);
  const double R = k.support_m();
  const double one_d = midpoint([&](double z) { return k.reduced(1, z); }, -R, R, 200000);
  const double two_d =
      midpoint([&](double rho) { return 2.0 * kPi * rho * k.reduced(2, rho); }, 0.0, R, 200000);
  EXPECT_NEAR(one_d, 1.0, 1e-7);
  EXPECT_NEAR(two_d, 1.0, 1e-6);
  EXPECT_EQ(k.reduced(0, 5.0), 1.0);
  EXPECT_EQ(k.reduced(1, R * 1.0001), 0.0);
  EXPECT_EQ(k.reduced(2, R * 1.0001), 0.0);
}

TEST_P(KernelByType, MarginalsAreTheKernelIntegratedOverTheAveragedAxes) {
  const Kernel k(GetParam(), 1.0);
  const double R = k.support_m();
  for (double z : {0.0, 0.1 * R, 0.37 * R, 0.71 * R, 0.93 * R}) {
    // psi_1(z) = int int psi dx dy = int_0^R 2 pi rho psi(sqrt(rho^2 + z^2)) d rho
    const double num1 = midpoint(
        [&](double rho) { return 2.0 * kPi * rho * k.value(std::sqrt(rho * rho + z * z)); },
        0.0,
        R,
        400000);
    EXPECT_NEAR(k.reduced(1, z), num1, 2e-5 * k.reduced(1, 0.0)) << "z = " << z;
    // psi_2(rho) = int psi(sqrt(rho^2 + y^2)) dy
    const double num2 =
        midpoint([&](double y) { return k.value(std::sqrt(y * y + z * z)); }, -R, R, 400000);
    EXPECT_NEAR(k.reduced(2, z), num2, 2e-5 * k.reduced(2, 0.0)) << "rho = " << z;
  }
}

TEST_P(KernelByType, SegmentIntegralMatchesBruteForce) {
  const Kernel k(GetParam(), 1.0);
  const double R = k.support_m();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int dims = 1; dims <= 3; ++dims) {
    // In 3D the Heaviside and the cut Gaussian (by exp(-9/2) psi(0) at 3w) jump at the support,
    // where the midpoint reference converges only like 1/n; their marginals are continuous.
    const double tol = dims < 3                               ? 1e-7
                       : GetParam() == KernelType::kHeaviside ? 1e-4
                       : GetParam() == KernelType::kGaussian  ? 2e-6
                                                              : 1e-7;
    for (int trial = 0; trial < 25; ++trial) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
      for (int a = 3 - dims; a < 3; ++a) {  // kept axes: z; y, z; x, y, z
        p[a] = 1.2 * R * u(rng);
        b[a] = 1.5 * R * u(rng);
      }
      const double exact = k.segment(dims, p, b);
      const double brute =
          midpoint([&](double s) { return k.reduced(dims, (p - s * b).norm()); }, 0.0, 1.0, 50000);
      EXPECT_NEAR(exact, brute, tol * k.reduced(dims, 0.0))
          << "dims " << dims << " trial " << trial;
    }
  }
}

TEST_P(KernelByType, VeryShortSegmentIsThePointValue) {
  const Kernel k(GetParam(), 1e-3);
  const Eigen::Vector3d p(0.2e-3, -0.1e-3, 0.3e-3);
  EXPECT_DOUBLE_EQ(k.segment(3, p, Eigen::Vector3d::Zero()), k.value(p.norm()));
  EXPECT_NEAR(
      k.segment(3, p, Eigen::Vector3d(1e-12, 0, 0)), k.value(p.norm()), 1e-9 * k.value(0.0));
}

std::string kname(const ::testing::TestParamInfo<KernelType>& p) {
  return std::string(to_string(p.param));
}
INSTANTIATE_TEST_SUITE_P(Kernels, KernelByType, ::testing::ValuesIn(kAll), kname);

TEST(Kernel, ConventionsAtTheCentre) {
  const double w = 2e-3;
  EXPECT_DOUBLE_EQ(Kernel(KernelType::kHeaviside, w).value(0.5 * w), 3.0 / (4.0 * kPi * w * w * w));
  EXPECT_DOUBLE_EQ(Kernel(KernelType::kLucy, w).value(0.0), 105.0 / (16.0 * kPi * w * w * w));
  // Gaussian: unit-variance shape; the cut-off renormalisation is a 2.9 % increase over the
  // untruncated 1/(2 pi w^2)^{3/2}.
  const double full = 1.0 / std::pow(2.0 * kPi * w * w, 1.5);
  EXPECT_NEAR(Kernel(KernelType::kGaussian, w).value(0.0) / full, 1.0 / 0.97070911, 1e-6);
  EXPECT_DOUBLE_EQ(Kernel(KernelType::kGaussian, w).support_m(), 3.0 * w);
  EXPECT_DOUBLE_EQ(Kernel(KernelType::kLucy, w).support_m(), w);
}

TEST(Kernel, BadInputNamesWhatWasExpected) {
  EXPECT_EQ(parse_kernel("lucy", "--kernel"), KernelType::kLucy);
  try {
    parse_kernel("box", "--kernel");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "--kernel: expected a kernel name (heaviside, gaussian or lucy), got 'box'");
  }
  EXPECT_INPUT_ERROR(Kernel(KernelType::kGaussian, 0.0),
                     "coarse-graining width: expected a finite width > 0 m, got 0");
  EXPECT_INPUT_ERROR(Kernel(KernelType::kGaussian, std::nan("")),
                     "coarse-graining width: expected a finite width > 0 m, got nan");
}

}  // namespace
}  // namespace fingering::coarsegrain
