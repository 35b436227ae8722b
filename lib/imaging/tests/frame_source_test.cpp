// Frame folders, decoding, selection, timestamps and video, on real files written here.
#include "fingering/imaging/frame_source.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "fingering/core/error.hpp"
#include "fingering/imaging/history.hpp"
#include "fingering/testing/input_error.hpp"
#include "frame_fixtures.hpp"

namespace fingering::imaging {
namespace {

namespace fs = std::filesystem;
using test_fixtures::TempDir;

using FolderTest = TempDir;

TEST_F(FolderTest, NaturalOrderAndCaseInsensitiveExtensions) {
  write("frame_10.png", 10);
  write("frame_2.png", 2);
  write("frame_1.png", 1);
  // Upper-case extensions are the same formats; OpenCV picks the encoder by extension, so write
  // a lower-case file and rename it.
  write("tmp.tif", 11);
  fs::rename(dir_ / "tmp.tif", dir_ / "frame_11.TIF");
  write_text("notes.txt", "not a frame");
  write(".hidden_0.png", 99);
  const FolderSource src(dir_);
  ASSERT_EQ(src.size(), 4u);
  EXPECT_EQ(src.path(0).filename(), "frame_1.png");
  EXPECT_EQ(src.path(1).filename(), "frame_2.png");
  EXPECT_EQ(src.path(2).filename(), "frame_10.png");
  EXPECT_EQ(src.path(3).filename(), "frame_11.TIF");
  for (std::size_t i = 0; i < src.size(); ++i) {
    const cv::Mat g = src.read(i);
    EXPECT_EQ(g.type(), CV_8UC1);
    EXPECT_EQ(g.at<std::uint8_t>(0, 0), std::vector<int>({1, 2, 10, 11})[i]);
  }
}

TEST_F(FolderTest, SelectionIndexesTheSortedList) {
  for (int i = 0; i < 10; ++i) write("f" + std::to_string(i) + ".png", i);
  const FolderSource src(dir_, {.start = 1, .stop = 8, .step = 3});
  ASSERT_EQ(src.size(), 3u);  // 1, 4, 7
  EXPECT_EQ(src.total(), 10u);
  EXPECT_EQ(src.index(0), 1u);
  EXPECT_EQ(src.index(1), 4u);
  EXPECT_EQ(src.index(2), 7u);
  EXPECT_EQ(src.read(2).at<std::uint8_t>(0, 0), 7);
  EXPECT_EQ(FolderSource(dir_, {.start = 8}).size(), 2u);

  EXPECT_EQ(error_of([&] { FolderSource(dir_, {.start = 10}); }),
            "start 10: the folder '" + dir_.string() + "' has only 10 frames (indices 0..9)");
  EXPECT_EQ(error_of([&] { FolderSource(dir_, {.step = 0}); }),
            "step: expected an integer >= 1, got 0");
  EXPECT_EQ(error_of([&] { FolderSource(dir_, {.start = 5, .stop = 5}); }),
            "stop 5: must be greater than start 5");
  // The caller names the bounds (the CLI passes its flags).
  const FrameSelection named{.start = 5, .stop = 5, .names = {"--start", "--stop", "--step"}};
  EXPECT_EQ(error_of([&] { FolderSource(dir_, named); }),
            "--stop 5: must be greater than --start 5");
}

TEST_F(FolderTest, SixteenBitAndColourFramesDecodeToOneChannel) {
  write("a_0.tif", 40000, {16, 8}, CV_16U);
  write("a_1.png", 1234, {16, 8}, CV_16U);
  const FolderSource src(dir_);
  EXPECT_EQ(src.depth(), CV_16U);
  EXPECT_EQ(src.read(0).type(), CV_16UC1);
  EXPECT_EQ(src.read(0).at<std::uint16_t>(3, 3), 40000);
  EXPECT_EQ(src.read(1).at<std::uint16_t>(3, 3), 1234);

  const cv::Mat colour(8, 16, CV_8UC3, cv::Scalar(10, 20, 30));  // B, G, R
  const fs::path c = dir_ / "colour.jpg";
  ASSERT_TRUE(cv::imwrite(c.string(), colour, {cv::IMWRITE_JPEG_QUALITY, 100}));
  const cv::Mat g = decode_frame(c);
  EXPECT_EQ(g.type(), CV_8UC1);
  EXPECT_NEAR(g.at<std::uint8_t>(4, 8), 0.114 * 10 + 0.587 * 20 + 0.299 * 30, 2.0);
}

TEST_F(FolderTest, CorruptFrameNamesTheFile) {
  write("frame_0.png", 1);
  write_text("frame_1.png", "this is not a PNG file");
  write("frame_2.png", 3);
  const FolderSource src(dir_);
  EXPECT_EQ(src.read(0).at<std::uint8_t>(0, 0), 1);
  EXPECT_EQ(error_of([&] { src.read(1); }),
            (dir_ / "frame_1.png").string() + ": cannot decode image");
  EXPECT_EQ(src.read(2).at<std::uint8_t>(0, 0), 3);  // the caller may skip the bad one

  // A truncated JPEG: libjpeg alone would decode it and fill the missing part with grey.
  cv::Mat noise(64, 64, CV_8U);
  cv::randu(noise, 0, 255);
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(cv::imencode(".jpg", noise, bytes));
  bytes.resize(bytes.size() * 2 / 3);
  std::ofstream(dir_ / "cut.jpg", std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  EXPECT_EQ(error_of([&] { decode_frame(dir_ / "cut.jpg"); }),
            (dir_ / "cut.jpg").string() + ": cannot decode image (truncated JPEG)");
  write_text("empty.png", "");
  EXPECT_EQ(error_of([&] { decode_frame(dir_ / "empty.png"); }),
            (dir_ / "empty.png").string() + ": cannot decode image");
}

TEST_F(FolderTest, CorruptFirstFrameDoesNotBlockTheRest) {
  write_text("frame_0.png", "garbage");
  write("frame_1.png", 5, {20, 10});
  const FolderSource src(dir_);
  EXPECT_EQ(src.frame_size(), cv::Size(20, 10));
  EXPECT_EQ(src.reference().filename(), "frame_1.png");
  EXPECT_INPUT_ERROR(src.read(0), (dir_ / "frame_0.png").string() + ": cannot decode image");
}

TEST_F(FolderTest, FramesOfDifferentSizesAreAnError) {
  write("frame_0.png", 1, {32, 24});
  write("frame_1.png", 1, {30, 24});
  const FolderSource src(dir_);
  EXPECT_EQ(
      error_of([&] { src.read(1); }),
      (dir_ / "frame_1.png").string() + ": frame is 30x24 px, expected 32x24 px like frame_0.png");
  write("frame_2.png", 1000, {32, 24}, CV_16U);
  EXPECT_EQ(error_of([&] { FolderSource(dir_).read(2); }),
            (dir_ / "frame_2.png").string() + ": frame is 16-bit, expected 8-bit like frame_0.png");
}

TEST_F(FolderTest, EmptyOrMissingFolderIsAnError) {
  EXPECT_EQ(error_of([&] { FolderSource{dir_}; }),
            dir_.string() + ": no image files (expected .png, .tif, .tiff, .jpg, .jpeg or .bmp)");
  write_text("readme.txt", "x");
  EXPECT_INPUT_ERROR(
      FolderSource{dir_},
      dir_.string() + ": no image files (expected .png, .tif, .tiff, .jpg, .jpeg or .bmp)");
  EXPECT_EQ(error_of([&] { FolderSource{dir_ / "missing"}; }),
            (dir_ / "missing").string() + ": no such folder");
  write_text("bad.png", "x");
  EXPECT_EQ(error_of([&] { FolderSource{dir_}; }),
            (dir_ / "bad.png").string() +
                ": cannot decode image (and no other selected frame decodes either)");
}

TEST_F(FolderTest, ClassifySource) {
  EXPECT_EQ(classify_source(dir_), SourceKind::kFolder);
  const fs::path img = write("one.png", 1);
  EXPECT_INPUT_ERROR(
      classify_source(img),
      (dir_ / "one.png").string() + ": is a single image; pass the folder that holds the frames");
  write_text("movie.avi", "x");
  EXPECT_EQ(classify_source(dir_ / "movie.avi"), SourceKind::kVideo);
  EXPECT_INPUT_ERROR(classify_source(dir_ / "nothing"),
                     (dir_ / "nothing").string() + ": no such folder or video file");
  EXPECT_INPUT_ERROR(
      VideoReader(dir_ / "movie.avi"),
      (dir_ / "movie.avi").string() +
          ": cannot open video (no OpenCV backend reads it)");  // not a video after all
}

using ClockTest = TempDir;

TEST_F(ClockTest, FpsClock) {
  const FrameClock c = FrameClock::from_fps(25.0);
  EXPECT_DOUBLE_EQ(c.time_s(0), 0.0);
  EXPECT_DOUBLE_EQ(c.time_s(50), 2.0);
  EXPECT_FALSE(c.uses_timestamps());
  EXPECT_NO_THROW(c.require_frames(123));
  EXPECT_EQ(error_of([] { FrameClock::from_fps(0.0); }),
            "fps 0: expected a value in (0, 1e+06] frames/s (a camera frame rate)");
  // Issue 10: 1e308 was accepted; inf is named with the flag.
  EXPECT_EQ(error_of([] { FrameClock::from_fps(1e308, "--fps"); }),
            "--fps 1e+308: expected a value in (0, 1e+06] frames/s (a camera frame rate)");
  EXPECT_EQ(error_of([] { FrameClock::from_fps(HUGE_VAL, "--fps"); }),
            "--fps inf: expected a finite value in (0, 1e+06] frames/s (a camera frame rate)");
  EXPECT_NO_THROW(FrameClock::from_fps(1e6));
}

TEST_F(ClockTest, CsvWithHeaderAndBlankLines) {
  write_text("t.csv", "time_s\n0.0\n0.021\n\n0.05\r\n0.061\n");
  const FrameClock c = FrameClock::from_csv(dir_ / "t.csv");
  EXPECT_TRUE(c.uses_timestamps());
  EXPECT_EQ(c.count(), 4u);
  EXPECT_DOUBLE_EQ(c.time_s(2), 0.05);
  EXPECT_DOUBLE_EQ(c.time_s(3), 0.061);
  EXPECT_NO_THROW(c.require_frames(4));
  const std::string csv = (dir_ / "t.csv").string();
  EXPECT_EQ(error_of([&] { c.require_frames(5); }),
            csv + ": 4 timestamps for 5 frames (expected one per frame)");
  EXPECT_EQ(error_of([&] { c.time_s(4); }), csv + ": no timestamp for frame 4 (the file has 4)");
}

TEST_F(ClockTest, CsvErrorsNameFileAndLine) {
  const std::string csv = (dir_ / "t.csv").string();
  write_text("t.csv", "0.0\n0.1\nabc\n");
  EXPECT_EQ(error_of([&] { FrameClock::from_csv(csv); }),
            csv + ":3: expected a time in s, got 'abc'");
  write_text("t.csv", "t\n0.0\n0.2\n0.1\n");
  EXPECT_EQ(error_of([&] { FrameClock::from_csv(csv); }),
            csv + ":4: time 0.1 s is not after the previous time 0.2 s (timestamps must increase)");
  write_text("t.csv", "0.0\n0.1,5\n");
  EXPECT_EQ(error_of([&] { FrameClock::from_csv(csv); }),
            csv + ":2: expected one time in s per line, got '0.1,5'");
  write_text("t.csv", "header only\n");
  EXPECT_EQ(error_of([&] { FrameClock::from_csv(csv); }), csv + ": no timestamps");
  write_text("t.csv", "0.0\nnan\n");
  EXPECT_EQ(error_of([&] { FrameClock::from_csv(csv); }),
            csv + ":2: expected a time in s, got 'nan'");
  EXPECT_INPUT_ERROR(FrameClock::from_csv(dir_ / "missing.csv"),
                     (dir_ / "missing.csv").string() + ": cannot open timestamp file");
}

using VideoTest = TempDir;

TEST_F(VideoTest, SequentialReadWithSelection) {
  const fs::path file = dir_ / "clip.avi";
  cv::VideoWriter writer(
      file.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 20.0, cv::Size(64, 48), true);
  if (!writer.isOpened()) GTEST_SKIP() << "no MJPG video writer in this OpenCV build";
  for (int i = 0; i < 10; ++i) writer.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(20 * i + 10)));
  writer.release();

  VideoReader all(file);
  EXPECT_NEAR(all.fps(), 20.0, 1e-6);
  cv::Mat g;
  std::size_t index = 0;
  std::size_t n = 0;
  while (all.next(g, index)) {
    EXPECT_EQ(index, n);
    EXPECT_EQ(g.type(), CV_8UC1);
    EXPECT_NEAR(g.at<std::uint8_t>(24, 32), 20.0 * static_cast<double>(n) + 10.0, 4.0);
    ++n;
  }
  EXPECT_EQ(n, 10u);

  VideoReader some(file, {.start = 2, .stop = 9, .step = 3});
  std::vector<std::size_t> got;
  while (some.next(g, index)) {
    got.push_back(index);
    EXPECT_NEAR(g.at<std::uint8_t>(0, 0), 20.0 * static_cast<double>(index) + 10.0, 4.0);
  }
  EXPECT_EQ(got, (std::vector<std::size_t>{2, 5, 8}));

  VideoReader past(file, {.start = 50});
  EXPECT_EQ(error_of([&] { past.next(g, index); }),
            "start 50: the video '" + file.string() + "' has only 10 frames");
}

TEST_F(FolderTest, OpenFramesChoosesTheSourceAndTheClock) {
  for (int i = 0; i < 4; ++i) write("f" + std::to_string(i) + ".png", 10 * i);
  TimeBase fps;
  fps.fps = 10.0;
  FrameInput in = open_frames(dir_, {}, fps);
  ASSERT_TRUE(in.folder.has_value());
  EXPECT_EQ(in.video, nullptr);
  EXPECT_EQ(in.expected_frames(), 4u);
  EXPECT_DOUBLE_EQ(in.clock->time_s(3), 0.3);
  write_text("t.csv", "time_s\n0\n0.5\n1\n2\n");
  TimeBase times;
  times.timestamps = dir_ / "t.csv";
  FrameSelection from1;
  from1.start = 1;
  const FrameInput csv = open_frames(dir_, from1, times);
  EXPECT_TRUE(csv.clock->uses_timestamps());
  EXPECT_EQ(csv.expected_frames(), 3u);
  EXPECT_DOUBLE_EQ(csv.clock->time_s(3), 2.0);
  TimeBase both = times;
  both.fps = 10.0;
  both.names = {.fps = "--fps", .timestamps = "--timestamps"};
  EXPECT_INPUT_ERROR(open_frames(dir_, {}, both),
                     "--fps and --timestamps: give one time base, not both");
  // A folder has no rate of its own.
  EXPECT_INPUT_ERROR(open_frames(dir_, {}, {}), "fps: required (or timestamps CSV)");
}

TEST_F(FolderTest, OpenFramesTakesAVideosOwnRate) {
  const fs::path file = dir_ / "clip.avi";
  cv::VideoWriter writer(
      file.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 20.0, cv::Size(64, 48), true);
  if (!writer.isOpened()) GTEST_SKIP() << "no MJPG video writer in this OpenCV build";
  for (int i = 0; i < 6; ++i) writer.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(20 * i + 10)));
  writer.release();
  FrameInput in = open_frames(file, {}, {});
  ASSERT_NE(in.video, nullptr);
  EXPECT_FALSE(in.folder.has_value());
  EXPECT_NEAR(in.clock->fps(), 20.0, 1e-6);
  EXPECT_EQ(in.expected_frames(), 6u);
}

}  // namespace
}  // namespace fingering::imaging
