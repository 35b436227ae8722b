// Frame sources stay quiet (issue 10): a broken PNG or JPEG, a non-video file and a short video
// give our one line naming the file or frame, and nothing from libpng, libjpeg or FFmpeg.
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
#include "fingering/imaging/frame_source.hpp"
#include "fingering/imaging/history.hpp"
#include "fingering/testing/input_error.hpp"
#include "frame_fixtures.hpp"

namespace fingering::imaging {
namespace {

namespace fs = std::filesystem;
using test_fixtures::TempDir;

using QuietTest = TempDir;

// A PNG cut short or with one flipped byte: our line only, libpng says nothing on stderr.
TEST_F(QuietTest, BrokenPngGivesOurLineAndNoLibpngChatter) {
  cv::Mat noise(48, 64, CV_8U);
  cv::randu(noise, 0, 255);
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(cv::imencode(".png", noise, bytes));
  const auto put = [&](const std::string& name, const std::vector<std::uint8_t>& b) {
    std::ofstream(dir_ / name, std::ios::binary)
        .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
    return dir_ / name;
  };
  std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<long>(bytes.size() / 2));
  std::vector<std::uint8_t> flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x40;  // inside IDAT
  const fs::path a = put("cut.png", cut);
  const fs::path b = put("flipped.png", flipped);
  testing::internal::CaptureStderr();
  const std::string cut_error = error_of([&] { decode_frame(a); });
  const std::string flip_error = error_of([&] { decode_frame(b); });
  const std::string chatter = testing::internal::GetCapturedStderr();
  EXPECT_EQ(chatter, "");
  EXPECT_EQ(cut_error.rfind(a.string() + ": cannot decode image (truncated PNG (chunk IDAT", 0), 0u)
      << cut_error;
  EXPECT_EQ(flip_error.rfind(
                b.string() + ": cannot decode image (corrupt PNG (CRC error in chunk IDAT", 0),
            0u)
      << flip_error;
  // The intact file still decodes, to the same pixels.
  const cv::Mat back = decode_frame(put("ok.png", bytes));
  EXPECT_EQ(cv::norm(back, noise, cv::NORM_INF), 0.0);
}

// A JPEG whose scan stops early (cut, then the end-of-image marker put back): libjpeg only
// warns ("Corrupt JPEG data: premature end of data segment")
// and OpenCV's decoder printed that and returned made-up pixels; now the frame fails with
// libjpeg's words in our line, and nothing reaches stderr. Intact JPEGs decode as OpenCV does.
TEST_F(QuietTest, CorruptJpegFailsWithLibjpegWordsInOurLine) {
  for (const int channels : {1, 3}) {
    cv::Mat noise(48, 64, channels == 1 ? CV_8UC1 : CV_8UC3);
    cv::randu(noise, 0, 255);
    std::vector<std::uint8_t> bytes;
    ASSERT_TRUE(cv::imencode(".jpg", noise, bytes));
    const fs::path ok = dir_ / "ok.jpg";
    std::ofstream(ok, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()),
               static_cast<std::streamsize>(bytes.size()));
    cv::Mat expected = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
    if (expected.channels() == 3) cv::cvtColor(expected, expected, cv::COLOR_BGR2GRAY);
    EXPECT_EQ(cv::norm(decode_frame(ok), expected, cv::NORM_INF), 0.0) << channels;

    std::vector<std::uint8_t> zeroed(bytes.begin(),
                                     bytes.begin() + static_cast<long>(bytes.size() / 2));
    zeroed.push_back(0xFF);
    zeroed.push_back(0xD9);
    const fs::path bad = dir_ / "zeroed.jpg";
    std::ofstream(bad, std::ios::binary)
        .write(reinterpret_cast<const char*>(zeroed.data()),
               static_cast<std::streamsize>(zeroed.size()));
    testing::internal::CaptureStderr();
    const std::string error = error_of([&] { decode_frame(bad); });
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
    EXPECT_EQ(error.rfind(bad.string() + ": cannot decode image (corrupt JPEG: ", 0), 0u) << error;
  }
}

// A file that is no video: one InputError, nothing from OpenCV, FFmpeg or GStreamer on stderr.
TEST_F(QuietTest, NonVideoFileGivesOurLineOnly) {
  write_text("notes.avi", std::string(5000, 'x'));
  testing::internal::CaptureStderr();
  const std::string error = error_of([&] { VideoReader r(dir_ / "notes.avi"); });
  const std::string chatter = testing::internal::GetCapturedStderr();
  EXPECT_EQ(chatter, "");
  EXPECT_EQ(error.rfind((dir_ / "notes.avi").string() + ": cannot open video", 0), 0u) << error;
}

fs::path write_clip(const fs::path& file, int frames) {
  cv::VideoWriter writer(
      file.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 20.0, cv::Size(64, 48), true);
  if (!writer.isOpened()) return {};
  cv::Mat noise(48, 64, CV_8UC3);
  for (int i = 0; i < frames; ++i) {
    cv::randu(noise, 0, 255);  // incompressible: each frame takes the same share of the file
    writer.write(noise);
  }
  writer.release();
  return file;
}

// The case: a video cut to half its bytes decoded 33 of 64 frames and exited 0.
TEST_F(QuietTest, TruncatedVideoNamesTheFrameWhereDecodingStopped) {
  const fs::path file = write_clip(dir_ / "clip.avi", 64);
  if (file.empty()) GTEST_SKIP() << "no MJPG video writer in this OpenCV build";
  fs::resize_file(file, fs::file_size(file) / 2);
  cv::Mat g;
  std::size_t index = 0;
  std::size_t n = 0;
  testing::internal::CaptureStderr();
  VideoReader strict(file);
  EXPECT_EQ(strict.frame_count_hint(), 64u);
  std::string error;
  try {
    while (strict.next(g, index)) ++n;
  } catch (const InputError& e) {
    error = e.what();
  }
  VideoReader lenient(file, {}, {.allow_short = true});
  std::size_t m = 0;
  while (lenient.next(g, index)) ++m;
  const std::string chatter = testing::internal::GetCapturedStderr();
  EXPECT_EQ(chatter, "");
  // About half the frames decode; both readers stop at the same one, and the error names it.
  EXPECT_GT(n, 20u);
  EXPECT_LT(n, 40u);
  EXPECT_EQ(m, n);
  EXPECT_EQ(lenient.truncated_at(), n);
  EXPECT_EQ(lenient.frames_decoded(), n);
  EXPECT_EQ(error.rfind(file.string() + ": decoding stopped at frame " + std::to_string(n) +
                            " of the 64 frames the container's header gives",
                        0),
            0u)
      << error;
}

TEST_F(QuietTest, CompleteVideoIsNotTruncated) {
  const fs::path file = write_clip(dir_ / "whole.avi", 12);
  if (file.empty()) GTEST_SKIP() << "no MJPG video writer in this OpenCV build";
  VideoReader r(file);
  cv::Mat g;
  std::size_t index = 0;
  std::size_t n = 0;
  while (r.next(g, index)) ++n;
  EXPECT_EQ(n, 12u);
  EXPECT_EQ(r.truncated_at(), 0u);
  EXPECT_EQ(r.frames_decoded(), 12u);
}

}  // namespace
}  // namespace fingering::imaging
