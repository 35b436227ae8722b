// TIFF stacks as a frame source (pages read in any order, like a folder's files) and timestamp
// tables with a header row; files written here with known content.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "fingering/core/error.hpp"
#include "fingering/imaging/frame_source.hpp"
#include "fingering/imaging/history.hpp"

namespace fingering::imaging {
namespace {

namespace fs = std::filesystem;

class StackCsv : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("fingering_stack_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write_text(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  // Pages whose grey level is 10 * (page + 1), so a test can tell which page it got.
  fs::path write_stack(const std::string& name, int pages, int type = CV_8U) {
    std::vector<cv::Mat> mats;
    const int unit = type == CV_16U ? 1000 : 10;
    for (int k = 0; k < pages; ++k)
      mats.emplace_back(cv::Size(32, 24), type, cv::Scalar(unit * (k + 1)));
    const fs::path p = dir_ / name;
    EXPECT_TRUE(cv::imwritemulti(p.string(), mats)) << p;
    return p;
  }
  template <class F>
  static std::string error_of(F f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(StackCsv, StackPagesAreFramesInAnyOrder) {
  const fs::path stack = write_stack("rec.tif", 6);
  EXPECT_EQ(tiff_page_count(stack), 6u);
  EXPECT_EQ(classify_source(stack), SourceKind::kStack);
  const FolderSource src(stack, {.start = 1, .step = 2});
  EXPECT_TRUE(src.is_stack());
  EXPECT_EQ(src.total(), 6u);
  ASSERT_EQ(src.size(), 3u);  // pages 1, 3, 5
  for (std::size_t i : {2u, 0u, 1u}) {
    const cv::Mat g = src.read(i);
    EXPECT_EQ(g.type(), CV_8UC1);
    EXPECT_EQ(g.at<std::uint8_t>(3, 4), 10 * (src.index(i) + 1)) << i;
  }
  EXPECT_EQ(src.index(2), 5u);
  EXPECT_EQ(src.frame_name(1), fs::absolute(stack).lexically_normal().string() + " page 3");
  EXPECT_EQ(error_of([&] { FolderSource(stack, {.start = 6}); }),
            "start 6: the stack '" + stack.string() + "' has only 6 frames (indices 0..5)");
}

TEST_F(StackCsv, SixteenBitStackStaysSixteenBitAndNamesDoNotMatter) {
  const fs::path stack = write_stack("rec.tif", 3, CV_16U);
  fs::rename(stack, dir_ / "camera.raw");  // content, not the name
  const fs::path renamed = dir_ / "camera.raw";
  EXPECT_EQ(classify_source(renamed), SourceKind::kStack);
  const FolderSource src(renamed);
  EXPECT_EQ(src.depth(), CV_16U);
  EXPECT_EQ(src.read(2).at<std::uint16_t>(0, 0), 3000);
}

TEST_F(StackCsv, OnePageTiffIsASingleImageAndOpenFramesTakesStacks) {
  const fs::path one = write_stack("one.tif", 1);
  EXPECT_EQ(error_of([&] { classify_source(one); }),
            one.string() +
                ": is a single image; pass the folder that holds the frames (a TIFF stack has "
                "more than one page)");
  const fs::path stack = write_stack("rec.tif", 4);
  write_text("t.csv", "frame,time_ms\n0,0\n1,2\n2,4\n3,6\n");
  TimeBase time;
  time.timestamps = dir_ / "t.csv";
  FrameInput in = open_frames(stack, {}, time);
  ASSERT_TRUE(in.folder);
  EXPECT_EQ(in.expected_frames(), 4u);
  EXPECT_DOUBLE_EQ(in.clock->time_s(3), 0.006);
  // One timestamp per page.
  write_text("short.csv", "time_s\n0\n1\n");
  time.timestamps = dir_ / "short.csv";
  EXPECT_EQ(error_of([&] { open_frames(stack, {}, time); }),
            (dir_ / "short.csv").string() + ": 2 timestamps for 4 frames (expected one per frame)");
}

TEST_F(StackCsv, TimestampTables) {
  // frame,time_s: the time column by its name; quotes, spaces and CRLF are fine.
  const fs::path a =
      write_text("a.csv", "frame, \"time_s\"\r\n0, 0.0\r\n1, 0.02\r\n\r\n2, 0.05\r\n");
  const FrameClock ca = FrameClock::from_csv(a);
  EXPECT_EQ(ca.count(), 3u);
  EXPECT_DOUBLE_EQ(ca.time_s(2), 0.05);
  // Semicolons, microseconds by the suffix, an extra column before and after.
  const FrameClock cb =
      FrameClock::from_csv(write_text("b.csv", "idx;t_us;exposure\n0;0;5\n1;250;5\n2;500;5\n"));
  EXPECT_DOUBLE_EQ(cb.time_s(2), 500e-6);
  // Tabs; a column named by the caller.
  const FrameClock cc =
      FrameClock::from_csv(write_text("c.csv", "frame\telapsed\n0\t1.5\n1\t2.5\n"), "elapsed");
  EXPECT_DOUBLE_EQ(cc.time_s(1), 2.5);
  // A one-column file keeps its old reading, with a unit by its header too.
  EXPECT_DOUBLE_EQ(FrameClock::from_csv(write_text("d.csv", "time_ms\n0\n40\n")).time_s(1), 0.04);
  EXPECT_DOUBLE_EQ(FrameClock::from_csv(write_text("e.csv", "0\n0.5\n")).time_s(1), 0.5);
}

TEST_F(StackCsv, TimestampTableErrorsNameFileAndLine) {
  const auto err = [&](const std::string& text, const std::string& column = "") {
    const fs::path p = write_text("t.csv", text);
    return error_of([&] { FrameClock::from_csv(p, column); });
  };
  const std::string f = (dir_ / "t.csv").string();
  EXPECT_EQ(err("frame,exposure\n0,1\n"),
            f + ":1: no time column in the header (frame, exposure; expected one named time, t "
                "or timestamp, with an optional unit suffix _s, _ms, _us or _ns)");
  EXPECT_EQ(err("t,time_s\n0,0\n"),
            f + ":1: several time columns in the header (t, time_s; expected one named time, t "
                "or timestamp, with an optional unit suffix _s, _ms, _us or _ns)");
  EXPECT_EQ(err("frame,time_s\n0,0\n", "when"),
            f + ":1: no column 'when' in the header (frame, time_s)");
  EXPECT_EQ(err("0,0.0\n1,0.1\n"),
            f + ":1: 2 columns but no header row naming them (expected e.g. 'frame,time_s' first)");
  EXPECT_EQ(err("frame,time_s\n0,0\n1\n"), f + ":3: expected 2 fields like the header, got 1");
  EXPECT_EQ(err("frame,time_s\n0,0\n1,soon\n"),
            f + ":3: expected a time in column 'time_s', got 'soon'");
  EXPECT_EQ(err("frame,time_s\n0,0.2\n1,0.1\n"),
            f + ":3: time 0.1 s is not after the previous time 0.2 s (timestamps must increase)");
  EXPECT_EQ(err("frame,time_s\n"), f + ": no timestamps");
}

}  // namespace
}  // namespace fingering::imaging
