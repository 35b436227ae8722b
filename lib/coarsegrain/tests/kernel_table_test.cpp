// The tables that speed up the Gaussian's and Lucy's 2D kernels (src/kernel_impl.hpp) against
// the closed forms and the Gauss-Legendre line integrals they replace.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>

#include "kernel_impl.hpp"

namespace fingering::coarsegrain {
namespace {

class KernelTableByType : public ::testing::TestWithParam<KernelType> {};

TEST_P(KernelTableByType, TablesAgreeWithTheExactFormulas) {
  detail::KernelParams exact = detail::make_params(GetParam(), 1.7e-3);
  detail::KernelParams tabled = exact;
  detail::KernelTables tables;
  detail::attach_tables(GetParam(), tabled, tables);
  ASSERT_NE(tabled.line2, nullptr);
  const double R = exact.R;
  const double peak = detail::reduced_exact<KernelType::kGaussian, 2>(exact, 0.0) *
                          (GetParam() == KernelType::kGaussian ? 1.0 : 0.0) +
                      detail::reduced_exact<KernelType::kLucy, 2>(exact, 0.0) *
                          (GetParam() == KernelType::kLucy ? 1.0 : 0.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_point = 0.0, worst_line = 0.0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double rho2 = R * R * std::abs(u(rng));
    const double a = GetParam() == KernelType::kGaussian
                         ? detail::reduced<KernelType::kGaussian, 2>(tabled, rho2) -
                               detail::reduced_exact<KernelType::kGaussian, 2>(exact, rho2)
                         : detail::reduced<KernelType::kLucy, 2>(tabled, rho2) -
                               detail::reduced_exact<KernelType::kLucy, 2>(exact, rho2);
    worst_point = std::max(worst_point, std::abs(a) / peak);
    const Eigen::Vector3d p(1.2 * R * u(rng), 0.0, 1.2 * R * u(rng)),
        b(1.5 * R * u(rng), 0.0, 1.5 * R * u(rng));
    const detail::Segment seg = detail::make_segment(exact, b);
    const double l = GetParam() == KernelType::kGaussian
                         ? detail::segment_value<KernelType::kGaussian, 2>(tabled, seg, p) -
                               detail::segment_value<KernelType::kGaussian, 2>(exact, seg, p)
                         : detail::segment_value<KernelType::kLucy, 2>(tabled, seg, p) -
                               detail::segment_value<KernelType::kLucy, 2>(exact, seg, p);
    worst_line = std::max(worst_line, std::abs(l) / peak);
  }
  EXPECT_LT(worst_point, 1e-9);
  // The reference itself (10-point Gauss-Legendre per half chord) is good to ~1e-8 here.
  EXPECT_LT(worst_line, 5e-8);
  RecordProperty("worst_point", std::to_string(worst_point));
  RecordProperty("worst_line", std::to_string(worst_line));
  std::printf("[ table ] %s: psi_2 %.1e, line integral %.1e (of psi_2(0))\n",
              std::string(to_string(GetParam())).c_str(),
              worst_point,
              worst_line);
}

INSTANTIATE_TEST_SUITE_P(Kernels,
                         KernelTableByType,
                         ::testing::Values(KernelType::kGaussian, KernelType::kLucy),
                         [](const ::testing::TestParamInfo<KernelType>& p) {
                           return std::string(to_string(p.param));
                         });

TEST(KernelTable, HeavisideNeedsNone) {
  detail::KernelParams k = detail::make_params(KernelType::kHeaviside, 1e-3);
  detail::KernelTables tables;
  detail::attach_tables(KernelType::kHeaviside, k, tables);
  EXPECT_EQ(k.line2, nullptr);
  EXPECT_EQ(k.reduced2, nullptr);
}

}  // namespace
}  // namespace fingering::coarsegrain
