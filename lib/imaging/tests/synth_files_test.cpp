// The synthetic generator's files (frames and truth that read back, formats, bit depths, the
// refusal to overwrite), its option checks and the mode-list parser.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "fingering/core/error.hpp"
#include "fingering/imaging/frame_source.hpp"
#include "fingering/imaging/synth.hpp"
#include "fingering/testing/input_error.hpp"
#include "synth_fixtures.hpp"

namespace fingering::imaging {
namespace {

namespace fs = std::filesystem;
using test_fixtures::small_options;

class SynthFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("fingering_synth_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(SynthFiles, WritesFramesAndTruthThatReadBack) {
  SynthOptions o = small_options();
  o.frames = 12;
  SynthWriteOptions w;
  w.threads = 3;
  w.command_line = "test";
  write_synth_frames(o, dir_, w, nullptr);
  const FolderSource src(dir_);
  ASSERT_EQ(src.size(), 12u);
  EXPECT_EQ(src.path(11).filename(), "frame_0011.png");
  // Parallel writing gives the same pixels as rendering in order.
  EXPECT_EQ(cv::countNonZero(src.read(7) != render_frame(o, 7)), 0);

  std::ifstream in(dir_ / "truth.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["frame_count"], 12);
  EXPECT_EQ(j["frames"].size(), 12u);
  EXPECT_EQ(j["frames"][5]["file"], "frame_0005.png");
  EXPECT_DOUBLE_EQ(j["frames"][5]["t_s"].get<double>(), 0.25);
  EXPECT_NEAR(j["geometry"]["box_width_mm"].get<double>(), 100.0, 1e-9);
  EXPECT_EQ(j["geometry"]["box_roi_px"], nlohmann::json({4, 0, 400, 240}));
  ASSERT_EQ(j["modes"].size(), 3u);
  EXPECT_DOUBLE_EQ(j["modes"][2]["m"].get<double>(), 4.5);
  EXPECT_NEAR(j["modes"][1]["k_per_mm"].get<double>(), 0.03, 1e-15);
  EXPECT_NEAR(j["modes"][1]["onset_s"].get<double>(), o.modes[1].onset_s(), 1e-12);
  EXPECT_NEAR(j["frames"][5]["a_mm"][1].get<double>(), o.modes[1].amplitude_m(0.25) * 1e3, 1e-12);
  EXPECT_EQ(j["dominant_mode"]["m"], 3.0);
}

TEST_F(SynthFiles, RefusesNonEmptyFolderWithoutForce) {
  SynthOptions o = small_options();
  o.frames = 3;
  write_synth_frames(o, dir_, {}, nullptr);
  try {
    write_synth_frames(o, dir_, {}, nullptr);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "output folder " + dir_.string() + ": folder is not empty (force writes into it)");
  }
  // --force removes stale frames of a longer earlier run, and only our files.
  o.frames = 5;
  SynthWriteOptions w;
  w.force = true;
  write_synth_frames(o, dir_, w, nullptr);
  std::ofstream(dir_ / "keep.txt") << "user file";
  o.frames = 2;
  write_synth_frames(o, dir_, w, nullptr);
  EXPECT_EQ(FolderSource(dir_).size(), 2u);
  EXPECT_TRUE(fs::exists(dir_ / "keep.txt"));
}

TEST_F(SynthFiles, FormatsAndBitDepths) {
  SynthOptions o = small_options();
  o.frames = 2;
  o.bit_depth = 16;
  SynthWriteOptions w;
  w.format = "tiff";
  write_synth_frames(o, dir_, w, nullptr);
  const FolderSource src(dir_);
  EXPECT_EQ(src.depth(), CV_16U);
  EXPECT_EQ(src.path(0).extension(), ".tiff");
  EXPECT_EQ(cv::countNonZero(src.read(1) != render_frame(o, 1)), 0);
  w.format = "jpg";
  w.force = true;
  EXPECT_INPUT_ERROR(
      write_synth_frames(o, dir_, w, nullptr),
      "bit_depth 16: format jpg holds 8-bit images only (use png or tiff)");  // JPEG is 8-bit
  w.format = "gif";
  o.bit_depth = 8;
  EXPECT_INPUT_ERROR(write_synth_frames(o, dir_, w, nullptr),
                     "format: expected png, tiff, jpg or bmp, got 'gif'");
  w.format = "bmp";
  write_synth_frames(o, dir_, w, nullptr);
  EXPECT_EQ(FolderSource(dir_).path(0).extension(), ".bmp");
}

TEST(SynthValidate, BadOptionsAreNamed) {
  SynthOptions o = small_options();
  o.frames = 0;
  EXPECT_INPUT_ERROR(validate(o), "frames: expected 1..1000000, got 0");
  o = small_options();
  o.modes[1].plateau_m = 0.0;
  try {
    validate(o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "modes entry 2: plateau must be > 0, got 0 m");
  }
  o = small_options();
  o.bit_depth = 12;
  EXPECT_INPUT_ERROR(validate(o), "bit_depth: expected 8 or 16, got 12");
}

TEST(SynthModes, ParsesTheModeList) {
  const auto modes = parse_modes("3:1.7:0.9:0.15:0.5,w5:1.2:2:0.3", 7);
  ASSERT_EQ(modes.size(), 2u);
  EXPECT_EQ(modes[0].m, 3.0);
  EXPECT_FALSE(modes[0].wall);
  EXPECT_EQ(modes[0].n_per_s, 1.7);
  EXPECT_DOUBLE_EQ(modes[0].a0_m, 0.9e-3);
  EXPECT_DOUBLE_EQ(modes[0].plateau_m, 0.15e-3);
  EXPECT_EQ(modes[0].phase_rad, 0.5);
  EXPECT_TRUE(modes[1].wall);
  EXPECT_EQ(modes[1].m, 5.0);
  EXPECT_DOUBLE_EQ(modes[1].a0_m, 2e-3);
  // A drawn phase depends on the seed and the entry's position only.
  const auto other = parse_modes("3:1.7:0.9:0.15,w5:1.2:2:0.3", 7);
  EXPECT_EQ(other[1].phase_rad, modes[1].phase_rad);
  EXPECT_NE(parse_modes("w5:1.2:2:0.3", 8)[0].phase_rad,
            parse_modes("w5:1.2:2:0.3", 7)[0].phase_rad);
  EXPECT_INPUT_ERROR(parse_modes("3:1.7:0.9:0.15,1:2", 1, "--modes"),
                     "--modes entry 2: expected m:n:A0_mm:plateau_mm[:phase_rad], got '1:2'");
}

}  // namespace
}  // namespace fingering::imaging
