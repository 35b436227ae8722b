#pragma once
// Frame -> binary phase mask -> interface height z(x) (paper Section 2D).
//
// Conventions (see docs/imaging.md):
// - The analysed region is the ROI (default: the whole frame) minus `wall_px` columns next to each
//   side wall (the paper disregards 10 px at each wall). The ROI's left edge is the left side wall:
//   x of ROI column c is its centre, x = (c + 0.5) / px_per_m, and the box (wall-to-wall) width is
//   roi.width / px_per_m.
// - Heavy particles lie on top. Pixel row r (0 = top row of the ROI) of an ROI of height H px
//   gives z = (H - r) / px_per_m: z is the height above the ROI's bottom edge of the TOP EDGE of
//   pixel r, where r is the first light pixel below the heavy one (the heavy/light pixel
//   boundary). A sharp interface at true height h px is found at round(h) px.
// - Heavy phase bright (the paper's experiments: white heavy, black light) or dark.
//
// **Example**:
//   ExtractOptions opt;
//   opt.px_per_m = 4000.0;                // 4 px/mm
//   opt.roi = {4, 0, 800, 640};            // x, y, w, h in px
//   InterfaceExtractor extract(opt);       // one per thread: it keeps scratch buffers
//   Interface f = extract(grey);           // grey: CV_8U or CV_16U, one channel
//   if (f.status == FrameStatus::kNoInterface) ... // whole frame one phase: name the file
#include <cstddef>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

namespace fingering::imaging {

enum class HeavyPhase { kBright, kDark };

enum class ThresholdMethod {
  kOtsu,      ///< Otsu's level over the analysed region, per frame (default)
  kFixed,     ///< ExtractOptions::fixed_level, in the frame's grey units
  kAdaptive,  ///< local mean over adaptive_block_px minus adaptive_offset (cv::adaptiveThreshold,
              ///< ADAPTIVE_THRESH_MEAN_C); needs a block larger than the fingers, see docs
};

enum class PreFilter { kNone, kMedian, kGaussian };

enum class InterfaceRule {
  /// The paper's rule: per column, the first change from heavy to light scanning down from the
  /// top of the ROI. Any light gap between heavy grains, or a dark grain, ends the scan there.
  kColumn,
  /// Robust rule (default): the boundary between the heavy region connected to the top of the
  /// analysed region (4-connected) and the light region connected to its bottom (8-connected).
  /// Per column, z is the first pixel of that bottom-connected light region scanning down.
  /// Isolated heavy specks and detached heavy clusters inside the light phase, and light holes
  /// (gaps, dark grains) inside the heavy phase, do not create interfaces.
  kAttached,
};

/// Region of interest in px; width == 0 and height == 0 mean the whole frame.
struct Roi {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
};

struct ExtractOptions {
  double px_per_m = 0.0;  ///< calibration, required (> 0); the CLI takes --px-per-mm
  Roi roi;                ///< default: whole frame
  int wall_px = 10;       ///< columns disregarded next to each side wall (paper: 10)
  HeavyPhase heavy = HeavyPhase::kBright;

  ThresholdMethod threshold = ThresholdMethod::kOtsu;
  double fixed_level = 128.0;   ///< kFixed: heavy-bright means grey > level (grey <= level if dark)
  int adaptive_block_px = 301;  ///< kAdaptive: odd window size of the local mean
  double adaptive_offset = 0.0;  ///< kAdaptive: C; heavy-bright means grey > local mean - C

  PreFilter prefilter = PreFilter::kNone;
  int prefilter_px = 5;  ///< odd kernel size (median on 16-bit frames: 3 or 5 only)

  int open_px = 0;   ///< morphological opening of the heavy mask, ellipse of this size (0 = off)
  int close_px = 0;  ///< closing after the opening (0 = off); sizes odd >= 3

  InterfaceRule rule = InterfaceRule::kAttached;

  /// kAttached only: light gaps narrower than this (an opening of the light region with a square
  /// of this size) do not make overhangs. Grain-scale roughness on steep finger flanks makes
  /// columns multi-valued over a grain or two; mushroom caps are much larger. 0 reports every
  /// multi-valued column. Default 3 mm (~2.5 heavy grains of the paper's 1.16 mm).
  double overhang_min_m = 3e-3;

  /// Frames whose thresholded split has a contrast (mu_heavy - mu_light) / sigma_within below
  /// this are reported kNoInterface with Interface::low_contrast set: any threshold splits a
  /// region of ONE phase too (at about 2.3-2.7: 2.66 for one Gaussian split at its mean), and
  /// its columns would look valid. Two phases give 4-7 on the synthetic frames. 0 disables.
  double min_contrast = 3.0;
};

/// The ROI in px with a whole-frame ROI resolved. Throws InputError when the ROI does not fit
/// the frame or leaves fewer than 2 columns after the wall exclusion or fewer than 2 rows.
Roi resolve_roi(const ExtractOptions& options, cv::Size frame);

/// Throws InputError naming the option for any inconsistency (px_per_m, kernel sizes, levels)
/// and, through resolve_roi, for an ROI that does not fit `frame`. `depth` is CV_8U or CV_16U.
void validate(const ExtractOptions& options, cv::Size frame, int depth);

/// Otsu's threshold of a CV_8U or CV_16U image (histogram of all its pixels, 256 or 65536 bins):
/// the level t maximising the between-class variance of {v <= t} and {v > t}. Where the
/// maximum spans a run of empty bins, the middle of the run is returned (so t may end in .5).
/// An image of one grey value returns that value.
double otsu_threshold(const cv::Mat& grey);

struct Segmentation {
  cv::Mat heavy;           ///< CV_8U, 255 = heavy phase, 0 = light; same size as the input
  double threshold = 0.0;  ///< the level used: Otsu's, the fixed level, or for kAdaptive the
                           ///< mean of the local threshold surface (mean of local means -/+ C);
                           ///< frame units
  double contrast = 0.0;   ///< (mu_1 - mu_0) / pooled within-class sigma of the split, before
                           ///< morphology (of v - local mean for kAdaptive); 0 if one class is
                           ///< empty, capped at 1e6
};

/// Pre-filter, threshold and morphological clean-up of an already cropped grey region.
Segmentation segment(const cv::Mat& grey_region, const ExtractOptions& options);

enum class ColumnState : std::uint8_t {
  kOk = 0,   ///< an interface was found in this column
  kNoHeavy,  ///< no heavy phase above any light in this column: z is set to the ROI top (H)
  kNoLight,  ///< heavy all the way down: z is set to the ROI bottom (0)
};

enum class FrameStatus {
  kOk,           ///< every analysed column has an interface
  kPartial,      ///< some columns have none (see Interface::state)
  kNoInterface,  ///< no column has one (frame all one phase, or the heavy phase is wrong), or
                 ///< the grey levels do not split into two phases (Interface::low_contrast)
};

const char* to_string(ColumnState state);
const char* to_string(FrameStatus status);

/// The interface of one frame. Vectors have one entry per analysed column (ROI minus walls),
/// left to right. No NaN anywhere: columns without an interface carry a defined z (ROI top or
/// bottom, see ColumnState) and state != kOk.
struct Interface {
  std::vector<double> x_m;          ///< column centres from the left side wall (ROI left edge)
  std::vector<double> z_m;          ///< interface height above the ROI bottom (first crossing)
  std::vector<double> z_deepest_m;  ///< lower edge of the top-connected heavy region in the
                                    ///< column; below z_m exactly where overhang[j] is set
  std::vector<ColumnState> state;
  std::vector<std::uint8_t> overhang;  ///< 1: the interface is multi-valued in this column
                                       ///< (top-connected heavy below the first crossing)
  std::size_t valid_columns = 0;
  std::size_t overhang_columns = 0;
  double threshold = 0.0;     ///< see Segmentation::threshold (0 for interface_from_mask)
  double contrast = 0.0;      ///< see Segmentation::contrast (0 for interface_from_mask)
  bool low_contrast = false;  ///< contrast < min_contrast: status forced to kNoInterface
  FrameStatus status = FrameStatus::kNoInterface;
  double box_width_m = 0.0;   ///< roi.width / px_per_m, wall to wall
  double roi_height_m = 0.0;  ///< roi.height / px_per_m
  int first_column_px = 0;    ///< ROI column of the first analysed column (= wall_px)

  bool valid(std::size_t j) const { return state[j] == ColumnState::kOk; }
};

/// Interface from a ready-made heavy mask covering the whole ROI (nonzero = heavy; walls
/// included, they are cut off here). Uses options.rule, px_per_m and wall_px only.
Interface interface_from_mask(const cv::Mat& heavy_roi, const ExtractOptions& options);

/// Reusable extraction with scratch buffers (one per thread; not thread-safe itself).
class InterfaceExtractor {
 public:
  /// Checks the frame-independent options now (InputError).
  explicit InterfaceExtractor(ExtractOptions options);
  ~InterfaceExtractor();
  InterfaceExtractor(InterfaceExtractor&&) noexcept;
  InterfaceExtractor& operator=(InterfaceExtractor&&) noexcept;

  /// grey: one channel, CV_8U or CV_16U. Throws InputError when the ROI does not fit it.
  Interface operator()(const cv::Mat& grey);
  const ExtractOptions& options() const { return options_; }

  struct Scratch;  // run sets, union-find arrays, masks: reused frame after frame

 private:
  ExtractOptions options_;
  std::unique_ptr<Scratch> scratch_;
};

/// One-shot convenience: InterfaceExtractor(options)(grey).
Interface extract_interface(const cv::Mat& grey, const ExtractOptions& options);

}  // namespace fingering::imaging
