#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <vector>

#include "fingering/core/atomic_file.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/natural_sort.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/testing/input_error.hpp"

namespace fingering {
namespace {

TEST(Parse, AcceptsNumbersAndRejectsJunkWithTheFlagName) {
  EXPECT_DOUBLE_EQ(parse_double("1.5e-3", "--eta"), 1.5e-3);
  EXPECT_DOUBLE_EQ(parse_double("+2", "--eta"), 2.0);
  EXPECT_DOUBLE_EQ(parse_double(" 3 ", "--eta"), 3.0);
  try {
    parse_double("abc", "--eta");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--eta: expected a finite number, got 'abc'");
  }
  EXPECT_INPUT_ERROR(parse_double("1.0x", "--eta"), "--eta: expected a finite number, got '1.0x'");
  EXPECT_INPUT_ERROR(parse_double("nan", "--eta"), "--eta: expected a finite number, got 'nan'");
  EXPECT_INPUT_ERROR(parse_double("inf", "--eta"), "--eta: expected a finite number, got 'inf'");
  EXPECT_INPUT_ERROR(parse_double("", "--eta"), "--eta: expected a finite number, got ''");
}

TEST(Parse, OneLineEscapesControlCharacters) {
  EXPECT_EQ(one_line("contact.friction=0.1"), "contact.friction=0.1");
  EXPECT_EQ(one_line("a\nb\rc\td"), "a\\nb\\rc\\td");
  EXPECT_EQ(one_line(std::string("x\x01y\x7f", 4)), "x\\x01y\\x7f");
  EXPECT_EQ(one_line("gr\xc3\xa9s"), "gr\xc3\xa9s");  // UTF-8 stays as it is
}

TEST(Parse, ListsAndRanges) {
  EXPECT_EQ(parse_double_list("1,2.5,3", "--k"), (std::vector<double>{1, 2.5, 3}));
  const auto r = parse_range("0.01:0.05:5", "--k-range");
  ASSERT_EQ(r.size(), 5u);
  EXPECT_DOUBLE_EQ(r.front(), 0.01);
  EXPECT_DOUBLE_EQ(r.back(), 0.05);
  EXPECT_NEAR(r[2], 0.03, 1e-15);
  EXPECT_INPUT_ERROR(parse_range("0.05:0.01:5", "--k-range"),
                     "--k-range: expected MIN <= MAX and an integer COUNT >= 1, got '0.05:0.01:5'");
  EXPECT_INPUT_ERROR(parse_range("0.01:0.05", "--k-range"),
                     "--k-range: expected MIN:MAX:COUNT, got '0.01:0.05'");
  EXPECT_INPUT_ERROR(
      parse_range("0.01:0.05:2.5", "--k-range"),
      "--k-range: expected MIN <= MAX and an integer COUNT >= 1, got '0.01:0.05:2.5'");
  EXPECT_EQ(parse_int_list("1,2,3,4", 4, "--roi"), (std::vector<long>{1, 2, 3, 4}));
  EXPECT_INPUT_ERROR(parse_int_list("1,2,3", 4, "--roi"),
                     "--roi: expected 4 comma-separated integers, got '1,2,3'");
}

TEST(NaturalSort, OrdersDigitRunsByValue) {
  std::vector<std::string> names = {
      "frame_10.png", "frame_2.png", "frame_1.png", "frame_02.png", "frame_100.png", "a.png"};
  std::sort(names.begin(), names.end(), [](const std::string& a, const std::string& b) {
    return natural_less(a, b);
  });
  EXPECT_EQ(
      names,
      (std::vector<std::string>{
          "a.png", "frame_1.png", "frame_02.png", "frame_2.png", "frame_10.png", "frame_100.png"}));
}

TEST(AtomicFile, NothingLeftBehindWithoutCommit) {
  const auto dir = std::filesystem::temp_directory_path() / "fingering_atomic_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto target = dir / "out.txt";
  {
    AtomicOutput out(target);
    std::ofstream(out.temp_path()) << "partial";
  }  // no commit: simulated failure
  EXPECT_FALSE(std::filesystem::exists(target));
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  write_text_atomically(target, "whole");
  std::ifstream in(target);
  std::string s;
  in >> s;
  EXPECT_EQ(s, "whole");
  EXPECT_INPUT_ERROR(check_can_write(target, false, "--out", "--force"),
                     "--out: '" + target.string() + "' exists; pass --force to overwrite it");
  EXPECT_INPUT_ERROR(check_can_write(target, false, "output"),
                     "output: '" + target.string() + "' exists; pass force to overwrite it");
  EXPECT_NO_THROW(check_can_write(target, true, "--out"));
  EXPECT_INPUT_ERROR(check_can_write(dir / "missing" / "x.h5", true, "--out"),
                     "--out: folder '" + (dir / "missing").string() + "' does not exist");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fingering
