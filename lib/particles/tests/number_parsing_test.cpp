// The dump readers' fast number parser (line_reader.hpp) against std::from_chars.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "line_reader.hpp"

namespace fingering::particles {
namespace {

TEST(NumberParsing, FastPathAgreesWithFromCharsBitForBit) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> mant(-10.0, 10.0);
  std::uniform_int_distribution<int> ex(-30, 30);
  int fast = 0;
  for (int k = 0; k < 300000; ++k) {
    const double x = mant(rng) * std::pow(10.0, ex(rng));
    char b[64];
    switch (k % 5) {
      case 0:
        std::snprintf(b, sizeof b, "%g", x);
        break;
      case 1:
        std::snprintf(b, sizeof b, "%.17g", x);
        break;
      case 2:
        std::snprintf(b, sizeof b, "%.6e", x);
        break;
      case 3:
        std::snprintf(b, sizeof b, "%.3f", x);
        break;
      default:
        std::snprintf(b, sizeof b, "%.10g", x);
        break;
    }
    const char* e = b + std::strlen(b);
    double expect = 0.0;
    auto [ptr, ec] = std::from_chars(b, e, expect);
    ASSERT_TRUE(ec == std::errc() && ptr == e) << b;
    double got = 0.0;
    ASSERT_TRUE(detail::scan_double(b, e, got)) << b;
    ASSERT_EQ(std::memcmp(&got, &expect, sizeof got), 0)
        << b << " fast " << got << " from_chars " << expect;
    double tmp = 0.0;
    if (detail::parse_double_prefix(b, e, tmp) == e) ++fast;
  }
  EXPECT_GT(fast, 150000) << "the fast path should take most dump-style tokens";
  // Tokens the fast path must refuse or reject.
  double v = 0.0;
  for (const char* bad : {"", "-", ".", "e5", "1e", "1.5x", "--1", "0x10", "1e+"}) {
    EXPECT_FALSE(detail::scan_double(bad, bad + std::strlen(bad), v)) << bad;
  }
  for (const char* ok :
       {"1.", ".5", "-0", "1E3", "123456789012345678901234", "1e300", "2.5e-300"}) {
    EXPECT_TRUE(detail::scan_double(ok, ok + std::strlen(ok), v)) << ok;
  }
  EXPECT_TRUE(detail::scan_double("nan", "nan" + 3, v));
  EXPECT_TRUE(std::isnan(v));
}

TEST(NumberParsing, IntegerIdsAcceptIntegralFloats) {
  std::int64_t v = 0;
  auto scan = [&](const char* s) { return detail::scan_int64(s, s + std::strlen(s), v); };
  EXPECT_TRUE(scan("1234"));
  EXPECT_EQ(v, 1234);
  EXPECT_TRUE(scan("12.0"));
  EXPECT_EQ(v, 12);
  EXPECT_TRUE(scan("1.5e3"));
  EXPECT_EQ(v, 1500);
  EXPECT_FALSE(scan("12.5"));
  EXPECT_FALSE(scan("abc"));
  EXPECT_TRUE(detail::id_lost_digits("1.23457e+06", 1234570));
  EXPECT_FALSE(detail::id_lost_digits("999999", 999999));
  EXPECT_FALSE(detail::id_lost_digits("1234567", 1234567));
}

}  // namespace
}  // namespace fingering::particles
