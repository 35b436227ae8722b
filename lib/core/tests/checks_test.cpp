// Range checks, memory budget, output-path collisions (fingering/core/checks.hpp) and the
// stderr capture, each against messages and file-system states built here.
#include "fingering/core/checks.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <utility>

#include "fingering/core/error.hpp"
#include "fingering/core/settings.hpp"
#include "fingering/core/stderr_capture.hpp"

namespace fingering {
namespace {

namespace fs = std::filesystem;

template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RequireInRange, AcceptsTheRangeAndItsClosedEnds) {
  EXPECT_EQ(require_in_range(2.0, Range::above(0.0, 1e4), "--px-per-mm", "scale"), 2.0);
  EXPECT_EQ(require_in_range(1e4, Range::above(0.0, 1e4), "--px-per-mm", "scale"), 1e4);
  EXPECT_EQ(require_in_range(0.0, 0.0, 1.0, "--x", ""), 0.0);
  EXPECT_EQ(require_in_range(1.0, 0.0, 1.0, "--x", ""), 1.0);
}

TEST(RequireInRange, NamesTheFlagTheValueTheRangeAndTheReason) {
  EXPECT_EQ(error_of([] {
              require_in_range(
                  0.0, Range::above(0.0, 1e4), "--px-per-mm", "image scale of the camera", "px/mm");
            }),
            "--px-per-mm 0: expected a value in (0, 10000] px/mm (image scale of the camera)");
  EXPECT_EQ(error_of([] { require_in_range(1e-300, Range::closed(0.01, 1e4), "--px-per-mm", ""); }),
            "--px-per-mm 1e-300: expected a value in [0.01, 10000]");
  EXPECT_EQ(error_of([] {
              require_in_range(1e308, Range::above(0.0, 1e6), "--fps", "a frame rate", "frames/s");
            }),
            "--fps 1e+308: expected a value in (0, 1e+06] frames/s (a frame rate)");
}

TEST(RequireInRange, NanAndInfNameTheFlag) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_of([&] { require_in_range(inf, 0.0, 1.0, "--dt", "a time step", "s"); }),
            "--dt inf: expected a finite value in [0, 1] s (a time step)");
  EXPECT_EQ(error_of([&] { require_in_range(-inf, 0.0, 1.0, "--dt", ""); }),
            "--dt -inf: expected a finite value in [0, 1]");
  // The open/closed ends hold for +-inf too: a range (0, inf) still rejects inf.
  EXPECT_NE(error_of([&] { require_in_range(inf, Range::above(0.0, inf), "--a", ""); }), "");
  const std::string e = error_of([&] { require_in_range(nan, 0.0, 1.0, "--phi", ""); });
  EXPECT_EQ(e.rfind("--phi ", 0), 0u) << e;
  EXPECT_NE(e.find("nan"), std::string::npos) << e;
}

TEST(RequireCountInRange, Integers) {
  EXPECT_EQ(require_count_in_range(5, 1, 10, "--frames", ""), 5);
  EXPECT_EQ(error_of([] { require_count_in_range(0, 1, 1000000, "--frames", "frames of a run"); }),
            "--frames 0: expected an integer in [1, 1000000] (frames of a run)");
}

TEST(StepCount, RoundsAndRefusesWhatDoesNotFit) {
  EXPECT_EQ(step_count(3.0, 2e-5, "duration_s"), 150000);
  EXPECT_EQ(step_count(0.0, 1e-5, "duration_s"), 0);
  EXPECT_EQ(step_count(1e-5 * 2.5000001, 1e-5, "x"), 3);
  // llround of these is undefined or wraps: 1e300 s would have been 0 steps (or negative).
  for (const auto& [seconds, dt] : {std::pair{1e300, 1e-5},
                                    std::pair{1.0, 1e-300},
                                    std::pair{std::nan(""), 1e-5},
                                    std::pair{1.0, 0.0},
                                    std::pair{-1.0, 1e-5}}) {
    try {
      step_count(seconds, dt, "duration_s");
      ADD_FAILURE() << seconds << " / " << dt << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("duration_s = ", 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find("at most 2^53"), std::string::npos) << e.what();
    }
  }
}

TEST(MemoryBudget, DefaultLimitIsHalfThePhysicalMemoryAtMost8GiB) {
  const std::uint64_t phys = physical_memory_bytes();
  ASSERT_GT(phys, 0u);
  const std::uint64_t expected = std::min<std::uint64_t>(std::uint64_t{8} << 30, phys / 2);
  EXPECT_EQ(default_memory_limit_bytes(), expected);
}

TEST(MemoryBudget, SaysWhatItWouldNeedAndTheLimit) {
  EXPECT_NO_THROW(require_memory_budget(1024.0, 2048, "grid"));
  EXPECT_EQ(error_of([] {
              require_memory_budget(3.0 * 1024 * 1024 * 1024,
                                    std::uint64_t{1} << 30,
                                    "--bin-mm 1e-06: the 2-D grid",
                                    "pass a larger --bin-mm");
            }),
            "--bin-mm 1e-06: the 2-D grid would need 3 GiB, more than the memory limit of 1 GiB "
            "(min(8 GiB, half the physical memory)); pass a larger --bin-mm");
  // Sizes are computed in double, so that 1e-9 mm bins cannot overflow before the check.
  const std::string e = error_of([] { require_memory_budget(1e30, 1024, "grid"); });
  EXPECT_EQ(e.rfind("grid would need ", 0), 0u) << e;
  EXPECT_NE(error_of([] { require_memory_budget(std::nan(""), 1024, "grid"); }), "");
  EXPECT_NE(error_of([] { require_memory_budget(HUGE_VAL, 1024, "grid"); }), "");
}

TEST(FreeSpace, RefusesMoreThanTheDiskHasAndNamesTheFolder) {
  const auto tmp = std::filesystem::temp_directory_path();
  EXPECT_NO_THROW(require_free_space(tmp, 1.0, "particles.h5"));
  const std::string e =
      error_of([&] { require_free_space(tmp, 1e30, "particles.h5", "free some space"); });
  EXPECT_EQ(e.rfind("particles.h5 needs ", 0), 0u) << e;
  EXPECT_NE(e.find("on the disk of '" + tmp.string() + "', which has "), std::string::npos) << e;
  EXPECT_NE(e.find(" free (free some space)"), std::string::npos) << e;
  EXPECT_NE(error_of([&] { require_free_space(tmp, std::nan(""), "x"); }), "");
  EXPECT_EQ(error_of([] {
              require_free_space("/no/such/folder", 1.0, "x");
            }).rfind("x: cannot read the free space of '/no/such/folder' (", 0),
            0u);
}

TEST(ByteText, Units) {
  EXPECT_EQ(byte_text(17), "17 B");
  EXPECT_EQ(byte_text(12.0 * 1024), "12 KiB");
  EXPECT_EQ(byte_text(320.0 * 1024 * 1024), "320 MiB");
  EXPECT_EQ(byte_text(1.5 * 1024 * 1024 * 1024), "1.5 GiB");
}

class OutputsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fingering_outputs_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add);
    fs::remove_all(dir_);
  }
  fs::path dir_;
};

TEST_F(OutputsTest, DistinctWritableOutputsPass) {
  EXPECT_NO_THROW(check_distinct_outputs({{"--out", dir_ / "r.h5"},
                                          {"--summary", dir_ / "s.json"},
                                          {"--csv-dir", dir_ / "csv" / "deeper", true},
                                          {"--unused", ""}}));
}

TEST_F(OutputsTest, SamePathUnderTwoFlagsIsRefused) {
  // Spelled differently, resolved to the same file.
  fs::create_directories(dir_ / "sub");
  const fs::path a = dir_ / "x.h5";
  const fs::path b = dir_ / "sub" / ".." / "x.h5";
  EXPECT_EQ(error_of([&] {
              check_distinct_outputs({{"--out", a}, {"--summary", b}});
            }),
            "--summary '" + b.string() + "': same path as --out '" + a.string() +
                "' (each output needs its own path)");
  // Relative and absolute.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_);
  const std::string rel = error_of([&] {
    check_distinct_outputs({{"--out", "x.h5"}, {"--summary", a}});
  });
  fs::current_path(cwd);
  EXPECT_NE(rel.find("same path as --out 'x.h5'"), std::string::npos) << rel;
}

TEST_F(OutputsTest, AnOutputThatIsAnInputIsRefused) {
  const fs::path in = dir_ / "dump.txt";
  std::ofstream(in) << "x";
  EXPECT_EQ(error_of([&] {
              check_distinct_outputs({{"--out", in}}, {in});
            }),
            "--out '" + in.string() + "': is also an input (writing it would replace the input)");
}

TEST_F(OutputsTest, FoldersAndFilesMustFitWhatTheFlagWrites) {
  fs::create_directories(dir_ / "existing");
  std::ofstream(dir_ / "file.txt") << "x";
  EXPECT_EQ(error_of([&] {
              check_distinct_outputs({{"--out", dir_ / "existing"}});
            }),
            "--out '" + (dir_ / "existing").string() + "': is a folder, expected a file name");
  EXPECT_EQ(error_of([&] {
              check_distinct_outputs({{"--csv-dir", dir_ / "file.txt", true}});
            }),
            "--csv-dir '" + (dir_ / "file.txt").string() + "': exists and is not a folder");
  // A folder below a file cannot be created.
  const std::string below = error_of([&] {
    check_distinct_outputs({{"--csv-dir", dir_ / "file.txt" / "csv", true}});
  });
  EXPECT_NE(below.find("cannot create the folder"), std::string::npos) << below;
  EXPECT_EQ(error_of([&] {
              check_distinct_outputs({{"--out", dir_ / "missing" / "r.h5"}});
            }),
            "--out '" + (dir_ / "missing" / "r.h5").string() + "': folder '" +
                (dir_ / "missing").string() + "' does not exist");
}

TEST_F(OutputsTest, UnwritableFoldersAreRefused) {
  if (::geteuid() == 0) GTEST_SKIP() << "root may write anywhere";
  fs::create_directories(dir_ / "ro");
  fs::permissions(dir_ / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_NE(error_of([&] {
              check_distinct_outputs({{"--out", dir_ / "ro" / "r.h5"}});
            }).find("not writable"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              check_distinct_outputs({{"--csv-dir", dir_ / "ro" / "csv", true}});
            }).find("not writable"),
            std::string::npos);
  fs::permissions(dir_ / "ro", fs::perms::owner_all);
}

TEST(StderrCapture, TakesWhatIsWrittenToFd2AndRestoresIt) {
  testing::internal::CaptureStderr();  // gtest's own redirect, to see what would reach stderr
  std::string got;
  {
    StderrCapture quiet;
    std::fprintf(stderr, "libpng warning: one\n");
    (void)!::write(2, "[mjpeg @ 0x1] two\r\n", 19);
    std::fprintf(stderr, "libpng warning: one\n");  // repeats are dropped
    got = quiet.text();
    EXPECT_EQ(quiet.suffix(), " (" + got + ")");
  }
  std::fprintf(stderr, "after\n");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "after\n");
  EXPECT_EQ(got, "libpng warning: one; [mjpeg @ 0x1] two");
  StderrCapture empty;
  EXPECT_EQ(empty.text(), "");
  EXPECT_EQ(empty.suffix(), "");
}

// A FIFO given as --config or --initial blocked the read for ever (issue 23 #9): the path's type
// is checked before it is opened, and the settings' TOML reader does so.
TEST(RegularFile, AFifoAFolderAndAMissingFileAreRefusedByType) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("fingering_regular_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::filesystem::path fifo = dir / "pipe.toml", file = dir / "run.toml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::ofstream(file) << "duration_s = 1\n";
  auto error_of = [](const std::filesystem::path& p) {
    try {
      require_regular_file(p, "a TOML config file");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(
      error_of(fifo),
      fifo.string() + ": is a FIFO (named pipe), not a regular file (expected a TOML config file)");
  EXPECT_EQ(error_of(dir),
            dir.string() + ": is a folder, not a regular file (expected a TOML config file)");
  EXPECT_EQ(error_of(dir / "none"),
            (dir / "none").string() + ": no such file (expected a TOML config file)");
  EXPECT_EQ(error_of(file), "");
  std::set<std::string> set;
  try {
    core::load_toml_file(core::FieldTable{}, fifo, set);
    ADD_FAILURE() << "the FIFO was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a FIFO (named pipe)"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fingering
