// The frame loop on threads (core/parallel.hpp): the history is the same for any thread count,
// in frame order, and a frame that fails on a worker is reported to the caller by name.
#include "fingering/imaging/history.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "fingering/core/error.hpp"
#include "fingering/imaging/synth.hpp"

namespace fingering::imaging {
namespace {

namespace fs = std::filesystem;

class History : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("fingering_history_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    synth_.px_per_m = 4000.0;
    synth_.wall_px = 4;
    synth_.width_px = 208;
    synth_.height_px = 240;
    synth_.frames = 23;  // not a multiple of any batch: the last batch is partial
    synth_.fps = 20.0;
    synth_.modes = {{2.0, 1.2, 0.5e-3, 0.5e-3, 0.3}, {3.0, 1.6, 0.3e-3, 0.4e-3, 2.0}};
    synth_.seed = 7;
    SynthWriteOptions w;
    w.threads = 2;
    write_synth_frames(synth_, dir_, w, nullptr);
  }
  void TearDown() override { fs::remove_all(dir_); }

  HistoryOptions options(unsigned threads) const {
    HistoryOptions o;
    o.extract.px_per_m = synth_.px_per_m;
    o.extract.roi = interior_roi(synth_);
    o.extract.heavy = synth_.heavy;
    o.threads = threads;
    return o;
  }

  SynthOptions synth_;
  fs::path dir_;
};

TEST_F(History, TheSameForAnyThreadCountInFrameOrder) {
  const FolderSource src(dir_);
  const FrameClock clock = FrameClock::from_fps(synth_.fps);
  const ExtractedHistory one = extract_history(src, clock, options(1));
  ASSERT_EQ(one.history.frames(), 23u);
  for (std::size_t i = 0; i < 23; ++i) {
    EXPECT_DOUBLE_EQ(one.history.time_s[i], static_cast<double>(i) / synth_.fps);
    EXPECT_EQ(fs::path(one.frame_files[i]).filename(), src.path(i).filename());
  }
  for (unsigned threads : {2u, 3u, 8u}) {
    const ExtractedHistory many = extract_history(src, clock, options(threads));
    EXPECT_EQ(many.history.time_s, one.history.time_s) << threads;
    EXPECT_EQ(many.history.z_m, one.history.z_m) << threads;
    EXPECT_EQ(many.history.valid, one.history.valid) << threads;
    EXPECT_EQ(many.threshold, one.threshold) << threads;
    EXPECT_EQ(many.frame_files, one.frame_files) << threads;
  }
}

TEST_F(History, AFrameThatFailsOnAWorkerIsNamed) {
  // Frame 17 overwritten with bytes no decoder reads: the error of the worker that met it
  // reaches the caller, naming the file.
  const FolderSource src(dir_);
  const fs::path bad = src.path(17);
  { std::ofstream(bad, std::ios::trunc) << "not a png"; }
  HistoryOptions o = options(3);
  try {
    extract_history(src, FrameClock::from_fps(synth_.fps), o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(bad.filename().string()), std::string::npos) << m;
    EXPECT_NE(m.find("skip_bad"), std::string::npos) << m;
  }
  o.skip_bad = true;
  const ExtractedHistory h = extract_history(src, FrameClock::from_fps(synth_.fps), o);
  EXPECT_EQ(h.history.frames(), 22u);
  EXPECT_EQ(h.skipped, 1u);
  ASSERT_EQ(h.warnings.size(), 1u);
  EXPECT_NE(h.warnings[0].find(bad.filename().string()), std::string::npos) << h.warnings[0];
}

}  // namespace
}  // namespace fingering::imaging
