// Interface rules on constructed masks and grey images with a known answer per column.
#include "fingering/imaging/interface.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>

#include "fingering/core/error.hpp"
#include "fingering/testing/input_error.hpp"

namespace fingering::imaging {
namespace {

constexpr double kPx = 1000.0;  // 1 px per mm: heights in mm equal rows in px

// Heavy above row boundary[c] (rows 0..boundary-1 heavy), light below.
cv::Mat mask_from_boundary(const std::vector<int>& boundary, int rows) {
  cv::Mat m(rows, static_cast<int>(boundary.size()), CV_8U, cv::Scalar(0));
  for (int c = 0; c < m.cols; ++c) {
    for (int r = 0; r < boundary[static_cast<std::size_t>(c)]; ++r) m.at<std::uint8_t>(r, c) = 255;
  }
  return m;
}

ExtractOptions mask_options(InterfaceRule rule, int wall_px = 0) {
  ExtractOptions o;
  o.px_per_m = kPx;
  o.wall_px = wall_px;
  o.rule = rule;
  o.overhang_min_m = 0.0;
  return o;
}

std::vector<int> sine_boundary(int cols, int rows) {
  std::vector<int> b(static_cast<std::size_t>(cols));
  for (int c = 0; c < cols; ++c) {
    b[static_cast<std::size_t>(c)] = static_cast<int>(
        std::lround(rows / 2.0 + 20.0 * std::sin(2.0 * std::numbers::pi * 3.0 * c / cols)));
  }
  return b;
}

class BothRules : public ::testing::TestWithParam<InterfaceRule> {};

TEST_P(BothRules, KnownBoundaryPerColumnGivesExactHeights) {
  const int rows = 120;
  const std::vector<int> b = sine_boundary(200, rows);
  const cv::Mat mask = mask_from_boundary(b, rows);
  const Interface f = interface_from_mask(mask, mask_options(GetParam(), 10));
  ASSERT_EQ(f.z_m.size(), 180u);  // 200 columns minus 10 at each wall
  EXPECT_EQ(f.status, FrameStatus::kOk);
  EXPECT_EQ(f.valid_columns, 180u);
  EXPECT_EQ(f.overhang_columns, 0u);
  EXPECT_DOUBLE_EQ(f.box_width_m, 0.2);
  EXPECT_DOUBLE_EQ(f.roi_height_m, 0.12);
  EXPECT_EQ(f.first_column_px, 10);
  for (std::size_t j = 0; j < f.z_m.size(); ++j) {
    const int c = static_cast<int>(j) + 10;
    // First light row r = b[c]; z = (H - r) / px_per_m; x = column centre from the ROI's left.
    EXPECT_DOUBLE_EQ(f.z_m[j], (rows - b[static_cast<std::size_t>(c)]) / kPx) << "column " << c;
    EXPECT_DOUBLE_EQ(f.z_deepest_m[j], f.z_m[j]);
    EXPECT_DOUBLE_EQ(f.x_m[j], (c + 0.5) / kPx);
    EXPECT_TRUE(f.valid(j));
  }
}

TEST_P(BothRules, OverhangIsFlaggedNotMangled) {
  // A mushroom: flat interface at row 40, a stem (columns 45..54) down to row 70 and a cap
  // (columns 30..69, rows 70..79) below light. Columns 30..44 and 55..69 cross heavy -> light ->
  // heavy -> light.
  const int rows = 100;
  cv::Mat mask = mask_from_boundary(std::vector<int>(100, 40), rows);
  mask(cv::Rect(45, 40, 10, 30)).setTo(255);
  mask(cv::Rect(30, 70, 40, 10)).setTo(255);
  const Interface f = interface_from_mask(mask, mask_options(GetParam()));
  EXPECT_EQ(f.overhang_columns, 30u);
  for (int c = 0; c < 100; ++c) {
    const auto j = static_cast<std::size_t>(c);
    const bool cap_edge = (c >= 30 && c < 45) || (c >= 55 && c < 70);
    const bool stem = c >= 45 && c < 55;
    EXPECT_EQ(f.overhang[j] != 0, cap_edge) << "column " << c;
    const double upper = stem ? (rows - 80) / kPx : (rows - 40) / kPx;
    EXPECT_DOUBLE_EQ(f.z_m[j], upper) << "column " << c;  // first crossing, paper convention
    const double deepest = (cap_edge || stem) ? (rows - 80) / kPx : upper;
    EXPECT_DOUBLE_EQ(f.z_deepest_m[j], deepest) << "column " << c;
  }
}

TEST_P(BothRules, ColumnsWithoutInterfaceAreReported) {
  const int rows = 50;
  std::vector<int> b(60, 25);
  b[20] = 0;     // a light finger reaching the top of the ROI
  b[40] = rows;  // a heavy finger reaching the bottom
  const Interface f = interface_from_mask(mask_from_boundary(b, rows), mask_options(GetParam()));
  EXPECT_EQ(f.status, FrameStatus::kPartial);
  EXPECT_EQ(f.valid_columns, 58u);
  EXPECT_EQ(f.state[20], ColumnState::kNoHeavy);
  EXPECT_DOUBLE_EQ(f.z_m[20], rows / kPx);  // defined value (ROI top), no NaN
  EXPECT_EQ(f.state[40], ColumnState::kNoLight);
  EXPECT_DOUBLE_EQ(f.z_m[40], 0.0);  // ROI bottom
  EXPECT_FALSE(f.valid(20));
  EXPECT_TRUE(f.valid(21));
}

TEST_P(BothRules, WholeFrameOnePhaseHasNoInterface) {
  const cv::Mat light(40, 50, CV_8U, cv::Scalar(0));
  const cv::Mat heavy(40, 50, CV_8U, cv::Scalar(255));
  for (const cv::Mat* m : {&light, &heavy}) {
    const Interface f = interface_from_mask(*m, mask_options(GetParam()));
    EXPECT_EQ(f.status, FrameStatus::kNoInterface);
    EXPECT_EQ(f.valid_columns, 0u);
    for (double z : f.z_m) EXPECT_FALSE(std::isnan(z));
  }
  EXPECT_NE(std::string(to_string(FrameStatus::kNoInterface)).find("no interface"),
            std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Rules,
                         BothRules,
                         ::testing::Values(InterfaceRule::kColumn, InterfaceRule::kAttached));

TEST(AttachedRule, IgnoresSpecksClustersAndHoles) {
  const int rows = 100;
  cv::Mat mask = mask_from_boundary(std::vector<int>(80, 50), rows);
  mask.at<std::uint8_t>(70, 10) = 255;       // heavy speck in the light phase
  mask(cv::Rect(30, 60, 12, 8)).setTo(255);  // detached heavy cluster below the interface
  mask.at<std::uint8_t>(51, 60) = 255;       // speck one row below the interface
  mask(cv::Rect(54, 10, 4, 3)).setTo(0);     // light hole (a gap) inside the heavy phase
  mask.at<std::uint8_t>(20, 5) = 0;          // single dark pixel in the heavy phase

  const Interface robust = interface_from_mask(mask, mask_options(InterfaceRule::kAttached));
  EXPECT_EQ(robust.status, FrameStatus::kOk);
  EXPECT_EQ(robust.overhang_columns, 0u);  // the cluster is not connected to the heavy layer
  for (double z : robust.z_m) EXPECT_DOUBLE_EQ(z, (rows - 50) / kPx);

  // The paper's rule stops at the first light pixel, so the holes fool it (and it calls the
  // heavy below them an overhang), while the specks and the cluster below the interface do not.
  const Interface paper = interface_from_mask(mask, mask_options(InterfaceRule::kColumn));
  EXPECT_DOUBLE_EQ(paper.z_m[55], (rows - 10) / kPx);
  EXPECT_DOUBLE_EQ(paper.z_m[5], (rows - 20) / kPx);
  EXPECT_EQ(paper.overhang[55], 1);
  EXPECT_DOUBLE_EQ(paper.z_m[10], (rows - 50) / kPx);
  EXPECT_DOUBLE_EQ(paper.z_m[35], (rows - 50) / kPx);
  EXPECT_DOUBLE_EQ(paper.z_m[60], (rows - 50) / kPx);
}

TEST(AttachedRule, GrainScaleNotchesAreNotOverhangsUnlessAskedFor) {
  // A flank with a one-grain notch: heavy above row 50, plus a 3 px light notch cut sideways
  // into the heavy at rows 40..42 of columns 20..29 and open to a light finger at column 30.
  const int rows = 80;
  std::vector<int> b(60, 50);
  for (int c = 30; c < 40; ++c) b[static_cast<std::size_t>(c)] = 10;  // a light finger
  cv::Mat mask = mask_from_boundary(b, rows);
  mask(cv::Rect(20, 40, 10, 3)).setTo(0);
  ExtractOptions o = mask_options(InterfaceRule::kAttached);
  o.overhang_min_m = 0.0;
  const Interface raw = interface_from_mask(mask, o);
  EXPECT_EQ(raw.overhang_columns, 10u);  // heavy below the notch in columns 20..29
  EXPECT_DOUBLE_EQ(raw.z_m[25], (rows - 40) / kPx);
  EXPECT_DOUBLE_EQ(raw.z_deepest_m[25], (rows - 50) / kPx);
  o.overhang_min_m = 5e-3;  // 5 px at 1 px/mm: the 3 px notch is roughness
  const Interface smooth = interface_from_mask(mask, o);
  EXPECT_EQ(smooth.overhang_columns, 0u);
  EXPECT_DOUBLE_EQ(smooth.z_m[25], (rows - 40) / kPx);  // z itself is never smoothed
}

TEST(Segmentation, OtsuMatchesOpenCvOnNoisyBimodalImages) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> dark(60.0, 15.0);
  std::normal_distribution<double> bright(190.0, 25.0);
  cv::Mat img(200, 300, CV_8U);
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      const double v = r < 80 ? bright(rng) : dark(rng);
      img.at<std::uint8_t>(r, c) = cv::saturate_cast<std::uint8_t>(v);
    }
  }
  cv::Mat cv_mask;
  const double cv_t = cv::threshold(img, cv_mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  const double t = otsu_threshold(img);
  EXPECT_DOUBLE_EQ(t, cv_t);  // no empty bins near the optimum, so no tie run
  EXPECT_GT(t, 60.0);
  EXPECT_LT(t, 190.0);

  ExtractOptions o;
  o.px_per_m = kPx;
  const Segmentation seg = segment(img, o);
  EXPECT_EQ(cv::countNonZero(seg.heavy != cv_mask), 0);

  // 16-bit: the same image * 257 gives the same partition (threshold in 16-bit units).
  cv::Mat img16;
  img.convertTo(img16, CV_16U, 257.0);
  const Segmentation seg16 = segment(img16, o);
  EXPECT_EQ(cv::countNonZero(seg16.heavy != cv_mask), 0);
  EXPECT_GE(seg16.threshold, 257.0 * t);
  EXPECT_LT(seg16.threshold, 257.0 * (t + 1.0));
}

TEST(Segmentation, UniformFrameHasNoInterface) {
  ExtractOptions o;
  o.px_per_m = kPx;
  const Interface f = extract_interface(cv::Mat(60, 80, CV_8U, cv::Scalar(120)), o);
  EXPECT_EQ(f.status, FrameStatus::kNoInterface);
  EXPECT_TRUE(f.low_contrast);
  EXPECT_DOUBLE_EQ(f.contrast, 0.0);
  EXPECT_DOUBLE_EQ(f.threshold, 120.0);
}

TEST(Segmentation, OtsuOfTwoLevelsLiesBetweenThem) {
  cv::Mat img(10, 10, CV_8U, cv::Scalar(50));
  img(cv::Rect(0, 0, 10, 4)).setTo(200);
  const double t = otsu_threshold(img);
  EXPECT_DOUBLE_EQ(t, 124.5);  // middle of the equivalent levels 50..199
  EXPECT_DOUBLE_EQ(otsu_threshold(cv::Mat(5, 5, CV_8U, cv::Scalar(77))), 77.0);
}

TEST(Segmentation, AdaptiveMatchesOpenCvAndReportsTheMeanLevel) {
  // Two phases under an illumination ramp that defeats a single global level.
  cv::Mat img(120, 240, CV_8U);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 6.0);
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      const double light = 40.0 + 0.6 * c;  // left dark, right brighter
      const double v = (r < 60 ? light + 70.0 : light) + noise(rng);
      img.at<std::uint8_t>(r, c) = cv::saturate_cast<std::uint8_t>(v);
    }
  }
  ExtractOptions o;
  o.px_per_m = kPx;
  o.threshold = ThresholdMethod::kAdaptive;
  o.adaptive_block_px = 241;
  o.adaptive_offset = 0.0;
  o.wall_px = 0;
  const Segmentation seg = segment(img, o);
  cv::Mat expected;
  cv::adaptiveThreshold(
      img, expected, 255, cv::ADAPTIVE_THRESH_MEAN_C, cv::THRESH_BINARY, 241, 0.0);
  EXPECT_EQ(cv::countNonZero(seg.heavy != expected), 0);
  EXPECT_FALSE(std::isnan(seg.threshold));
  EXPECT_GT(seg.threshold, 40.0);
  EXPECT_LT(seg.threshold, 250.0);
  const Interface f = extract_interface(img, o);
  EXPECT_EQ(f.status, FrameStatus::kOk);
  for (double z : f.z_m) EXPECT_NEAR(z, 60.0 / kPx, 2.0 / kPx);
}

TEST(Segmentation, HeavyDarkInvertsTheMask) {
  cv::Mat img(60, 80, CV_8U, cv::Scalar(200));
  img(cv::Rect(0, 0, 80, 25)).setTo(40);  // heavy (dark) on top
  ExtractOptions o;
  o.px_per_m = kPx;
  o.heavy = HeavyPhase::kDark;
  const Interface dark = extract_interface(img, o);
  EXPECT_EQ(dark.status, FrameStatus::kOk);
  for (double z : dark.z_m) EXPECT_DOUBLE_EQ(z, 35.0 / kPx);
  o.heavy = HeavyPhase::kBright;  // the wrong phase: bright is at the bottom
  EXPECT_EQ(extract_interface(img, o).status, FrameStatus::kNoInterface);
  o.threshold = ThresholdMethod::kFixed;
  o.fixed_level = 100.0;
  o.heavy = HeavyPhase::kDark;
  EXPECT_DOUBLE_EQ(extract_interface(img, o).threshold, 100.0);
}

TEST(Segmentation, SubPixelConventionRoundsTheTrueHeight) {
  // A sharp step drawn with area coverage in a 100 px high ROI: row 69 spans heights 30..31 px
  // above the bottom. With the true interface at 30.3 px the row is 70 % heavy, at 30.7 px 30 %;
  // the fixed level 120 is the half-coverage grey, and z = round(true height).
  ExtractOptions o;
  o.px_per_m = kPx;
  o.wall_px = 2;
  o.threshold = ThresholdMethod::kFixed;
  o.fixed_level = 120.0;
  for (const auto& [height_px, expected_px] : {std::pair{30.3, 30.0}, std::pair{30.7, 31.0}}) {
    cv::Mat img(100, 40, CV_8U, cv::Scalar(20));
    img(cv::Rect(0, 0, 40, 69)).setTo(220);
    const double coverage = 31.0 - height_px;
    img(cv::Rect(0, 69, 40, 1)).setTo(cv::saturate_cast<std::uint8_t>(20.0 + coverage * 200.0));
    const Interface f = extract_interface(img, o);
    for (double z : f.z_m) EXPECT_DOUBLE_EQ(z, expected_px / kPx) << "true height " << height_px;
  }
}

TEST(Roi, CroppingAndWallsUseRoiCoordinates) {
  // Frame 300 x 200; ROI x=50..249, y=20..179 (h=160); interface at frame row 100.
  cv::Mat img(200, 300, CV_8U, cv::Scalar(30));
  img(cv::Rect(0, 0, 300, 100)).setTo(210);
  img(cv::Rect(50, 0, 4, 200)).setTo(0);  // dark walls inside the ROI
  img(cv::Rect(246, 0, 4, 200)).setTo(0);
  ExtractOptions o;
  o.px_per_m = 2000.0;  // 2 px/mm
  o.roi = {50, 20, 200, 160};
  o.wall_px = 10;
  const Interface f = extract_interface(img, o);
  ASSERT_EQ(f.z_m.size(), 180u);
  EXPECT_EQ(f.status, FrameStatus::kOk);
  EXPECT_DOUBLE_EQ(f.box_width_m, 0.1);
  EXPECT_DOUBLE_EQ(f.x_m.front(), 10.5 / 2000.0);
  for (double z : f.z_m) EXPECT_DOUBLE_EQ(z, (160.0 - 80.0) / 2000.0);
}

TEST(Validation, BadOptionsNameWhatIsWrong) {
  const cv::Mat img(100, 100, CV_8U, cv::Scalar(0));
  ExtractOptions o;
  o.px_per_m = kPx;
  o.roi = {10, 10, 100, 50};
  EXPECT_INPUT_ERROR(
      {
        try {
          extract_interface(img, o);
        } catch (const InputError& e) {
          EXPECT_STREQ(e.what(), "ROI 10,10,100,50 (x,y,w,h px) does not fit the 100x100 px frame");
          throw;
        }
      },
      "ROI 10,10,100,50 (x,y,w,h px) does not fit the 100x100 px frame");
  o.roi = {};
  o.wall_px = 50;
  EXPECT_INPUT_ERROR(
      extract_interface(img, o),
      "wall exclusion of 50 px at each side leaves fewer than 2 columns of the 100 px wide ROI");
  o.wall_px = 10;
  o.close_px = 4;
  EXPECT_INPUT_ERROR(InterfaceExtractor{o},
                     "closing size: expected an odd size >= 3 px (or 0 for off), got 4");
  o.close_px = 0;
  o.px_per_m = 0.0;
  EXPECT_INPUT_ERROR(InterfaceExtractor{o},
                     "pixel scale: expected a positive number of px per length, got 0 px/m");
  o.px_per_m = kPx;
  o.threshold = ThresholdMethod::kFixed;
  o.fixed_level = 300.0;
  EXPECT_INPUT_ERROR(extract_interface(img, o),
                     "threshold level 300: expected 0 <= level < 255 for 8-bit frames");
  o.threshold = ThresholdMethod::kOtsu;
  o.prefilter = PreFilter::kMedian;
  o.prefilter_px = 7;
  const cv::Mat img16(100, 100, CV_16U, cv::Scalar(0));
  EXPECT_INPUT_ERROR(extract_interface(img16, o),
                     "median filter of 7 px: OpenCV filters 16-bit frames with sizes 3 or 5 only");
  EXPECT_NO_THROW(extract_interface(img, o));
  const cv::Mat colour(100, 100, CV_8UC3, cv::Scalar(0, 0, 0));
  EXPECT_INPUT_ERROR(extract_interface(colour, o),
                     "frames must be one-channel 8- or 16-bit images");
}

}  // namespace
}  // namespace fingering::imaging
