// Thresholding: options checks, Otsu's level, pre-filters, adaptive threshold, clean-up.
#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/imaging/interface.hpp"
#include "segment_impl.hpp"

namespace fingering::imaging {
namespace {

void check_kernel(int size, const char* what, bool zero_allowed, int max_size = 999) {
  if (zero_allowed && size == 0) return;
  if (size < 3 || size % 2 == 0 || size > max_size) {
    throw InputError(std::string(what) + ": expected an odd size >= 3 px" +
                     (zero_allowed ? " (or 0 for off)" : "") + ", got " + std::to_string(size));
  }
}

// Histogram of a CV_8U or CV_16U image. Four interleaved partial histograms for 8-bit data
// avoid the store-to-load stall when neighbouring pixels share a grey value (grain textures).
std::vector<double> histogram(const cv::Mat& grey) {
  if (grey.depth() == CV_8U) {
    std::array<std::array<std::uint32_t, 256>, 4> h{};
    for (int r = 0; r < grey.rows; ++r) {
      const std::uint8_t* p = grey.ptr<std::uint8_t>(r);
      int c = 0;
      for (; c + 4 <= grey.cols; c += 4) {
        ++h[0][p[c]];
        ++h[1][p[c + 1]];
        ++h[2][p[c + 2]];
        ++h[3][p[c + 3]];
      }
      for (; c < grey.cols; ++c) ++h[0][p[c]];
    }
    std::vector<double> out(256);
    for (std::size_t v = 0; v < 256; ++v) out[v] = h[0][v] + h[1][v] + h[2][v] + h[3][v];
    return out;
  }
  std::vector<std::uint32_t> h(65536, 0);
  for (int r = 0; r < grey.rows; ++r) {
    const std::uint16_t* p = grey.ptr<std::uint16_t>(r);
    for (int c = 0; c < grey.cols; ++c) ++h[p[c]];
  }
  return {h.begin(), h.end()};
}

// Sums for the contrast of a two-class split: (mu_1 - mu_0) / sigma_within, where sigma_within^2
// is the pooled within-class variance. A region of one phase split by any threshold gives
// about 2.3-2.7 (2.66 for one Gaussian split at its mean); two phases give 4-7 on the synthetic
// frames. Capped at 1e6 so that noise-free images give a finite number.
struct ClassSums {
  double n[2] = {0.0, 0.0};
  double sum[2] = {0.0, 0.0};
  double sum_sq[2] = {0.0, 0.0};
  void add(int cls, double v, double count = 1.0) {
    n[cls] += count;
    sum[cls] += v * count;
    sum_sq[cls] += v * v * count;
  }
  double contrast() const {
    if (n[0] == 0.0 || n[1] == 0.0) return 0.0;
    const double m0 = sum[0] / n[0];
    const double m1 = sum[1] / n[1];
    const double within =
        (std::max(0.0, sum_sq[0] - n[0] * m0 * m0) + std::max(0.0, sum_sq[1] - n[1] * m1 * m1)) /
        (n[0] + n[1]);
    const double d = std::abs(m1 - m0);
    if (within <= 0.0) return d > 0.0 ? 1e6 : 0.0;
    return std::min(1e6, d / std::sqrt(within));
  }
};

double contrast_from_histogram(const std::vector<double>& h, double level) {
  ClassSums sums;
  for (std::size_t v = 0; v < h.size(); ++v) {
    if (h[v] > 0.0) sums.add(static_cast<double>(v) > level ? 1 : 0, static_cast<double>(v), h[v]);
  }
  return sums.contrast();
}

double otsu_from_histogram(const std::vector<double>& h);

// Applies a per-grey-value decision table: out = table[v] (255 heavy, 0 light).
void apply_table(const cv::Mat& grey, const std::vector<std::uint8_t>& table, cv::Mat& out) {
  out.create(grey.size(), CV_8U);
  for (int r = 0; r < grey.rows; ++r) {
    std::uint8_t* o = out.ptr<std::uint8_t>(r);
    if (grey.depth() == CV_8U) {
      const std::uint8_t* p = grey.ptr<std::uint8_t>(r);
      for (int c = 0; c < grey.cols; ++c) o[c] = table[p[c]];
    } else {
      const std::uint16_t* p = grey.ptr<std::uint16_t>(r);
      for (int c = 0; c < grey.cols; ++c) o[c] = table[p[c]];
    }
  }
}

void threshold_global(const cv::Mat& grey, double level, HeavyPhase heavy, cv::Mat& out) {
  if (grey.depth() == CV_8U) {
    // For integer greys v > level is v > floor(level): OpenCV's vectorised threshold gives the
    // same mask as the table below, ten times faster.
    cv::threshold(grey,
                  out,
                  std::floor(level),
                  255,
                  heavy == HeavyPhase::kBright ? cv::THRESH_BINARY : cv::THRESH_BINARY_INV);
    return;
  }
  const std::size_t n = grey.depth() == CV_8U ? 256 : 65536;
  std::vector<std::uint8_t> table(n);
  for (std::size_t v = 0; v < n; ++v) {
    const bool above = static_cast<double>(v) > level;
    table[v] = (above == (heavy == HeavyPhase::kBright)) ? 255 : 0;
  }
  apply_table(grey, table, out);
}

// cv::adaptiveThreshold(ADAPTIVE_THRESH_MEAN_C) computes a box mean of the source type with
// BORDER_REPLICATE|BORDER_ISOLATED and sets dst where src - mean > -ceil(C). For integer
// src - mean, "> -C" is the same test, so this reproduces it exactly on 8-bit frames and extends
// it to 16-bit ones (cv::adaptiveThreshold takes 8-bit only). We need the local mean anyway to
// report a threshold.
double threshold_adaptive(const cv::Mat& grey,
                          const ExtractOptions& o,
                          cv::Mat& out,
                          double& contrast) {
  cv::Mat mean;
  const int b = o.adaptive_block_px;
  cv::boxFilter(grey,
                mean,
                grey.depth(),
                cv::Size(b, b),
                cv::Point(-1, -1),
                true,
                cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
  const double c_off = o.adaptive_offset;
  const bool bright = o.heavy == HeavyPhase::kBright;
  out.create(grey.size(), CV_8U);
  // The contrast of an adaptive split is that of the residuals v - local mean, which is what the
  // split acts on (an illumination ramp would make the raw greys of each class overlap).
  ClassSums sums;
  const auto run_row = [&](const auto* v, const auto* m, std::uint8_t* dst, int cols) {
    for (int c = 0; c < cols; ++c) {
      const double d = static_cast<double>(v[c]) - static_cast<double>(m[c]);
      // Dark heavy mirrors the rule: "heavier than the local mean" means darker.
      const bool heavy = bright ? (d > -c_off) : (-d > -c_off);
      dst[c] = heavy ? 255 : 0;
      sums.add(heavy == bright ? 1 : 0, d);
    }
  };
  for (int r = 0; r < grey.rows; ++r) {
    if (grey.depth() == CV_8U) {
      run_row(grey.ptr<std::uint8_t>(r),
              mean.ptr<std::uint8_t>(r),
              out.ptr<std::uint8_t>(r),
              grey.cols);
    } else {
      run_row(grey.ptr<std::uint16_t>(r),
              mean.ptr<std::uint16_t>(r),
              out.ptr<std::uint8_t>(r),
              grey.cols);
    }
  }
  contrast = sums.contrast();
  return cv::mean(mean)[0] + (bright ? -c_off : c_off);
}

}  // namespace

Roi resolve_roi(const ExtractOptions& o, cv::Size frame) {
  Roi roi = o.roi;
  if (roi.width == 0 && roi.height == 0 && roi.x == 0 && roi.y == 0) {
    roi = {0, 0, frame.width, frame.height};
  }
  const auto roi_text = [&]() {
    return std::to_string(roi.x) + "," + std::to_string(roi.y) + "," + std::to_string(roi.width) +
           "," + std::to_string(roi.height);
  };
  if (roi.x < 0 || roi.y < 0 || roi.width <= 0 || roi.height <= 0 ||
      roi.x > frame.width - roi.width || roi.y > frame.height - roi.height) {
    throw InputError("ROI " + roi_text() + " (x,y,w,h px) does not fit the " +
                     std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                     " px frame");
  }
  if (o.wall_px < 0 || roi.width - 2 * o.wall_px < 2) {
    throw InputError("wall exclusion of " + std::to_string(o.wall_px) +
                     " px at each side leaves fewer than 2 columns of the " +
                     std::to_string(roi.width) + " px wide ROI");
  }
  if (roi.height < 2) {
    throw InputError("ROI " + roi_text() + " (x,y,w,h px) must be at least 2 px high");
  }
  return roi;
}

void validate(const ExtractOptions& o, cv::Size frame, int depth) {
  if (!(o.px_per_m > 0.0) || !std::isfinite(o.px_per_m)) {
    throw InputError("pixel scale: expected a positive number of px per length, got " +
                     number_text(o.px_per_m) + " px/m");
  }
  if (o.wall_px < 0) {
    throw InputError("wall exclusion: expected >= 0 px, got " + std::to_string(o.wall_px));
  }
  if (o.prefilter != PreFilter::kNone) check_kernel(o.prefilter_px, "pre-filter size", false);
  check_kernel(o.open_px, "opening size", true);
  check_kernel(o.close_px, "closing size", true);
  if (o.threshold == ThresholdMethod::kAdaptive) {
    check_kernel(o.adaptive_block_px, "adaptive threshold block", false, 65535);
    if (!std::isfinite(o.adaptive_offset)) {
      throw InputError("adaptive threshold offset: expected a finite number");
    }
  }
  if (!(o.min_contrast >= 0.0) || !std::isfinite(o.min_contrast)) {
    throw InputError("minimum contrast: expected >= 0, got " + number_text(o.min_contrast));
  }
  if (!(o.overhang_min_m >= 0.0) || !std::isfinite(o.overhang_min_m)) {
    throw InputError("overhang minimum size: expected >= 0, got " + number_text(o.overhang_min_m) +
                     " m");
  }
  if (o.threshold == ThresholdMethod::kFixed && !std::isfinite(o.fixed_level)) {
    throw InputError("threshold level: expected a finite number");
  }
  if (depth >= 0) {
    if (depth != CV_8U && depth != CV_16U) {
      throw InputError("frames must be 8- or 16-bit unsigned grey images");
    }
    const double max_grey = depth == CV_8U ? 255.0 : 65535.0;
    if (o.threshold == ThresholdMethod::kFixed &&
        (o.fixed_level < 0.0 || o.fixed_level >= max_grey)) {
      throw InputError("threshold level " + number_text(o.fixed_level) +
                       ": expected 0 <= level < " + number_text(max_grey) + " for " +
                       (depth == CV_8U ? "8" : "16") + "-bit frames");
    }
    if (o.prefilter == PreFilter::kMedian && depth == CV_16U && o.prefilter_px > 5) {
      throw InputError("median filter of " + std::to_string(o.prefilter_px) +
                       " px: OpenCV filters 16-bit frames with sizes 3 or 5 only");
    }
  }
  if (frame.width > 0 && frame.height > 0) resolve_roi(o, frame);
}

double otsu_threshold(const cv::Mat& grey) {
  FINGERING_ASSERT(grey.channels() == 1 && (grey.depth() == CV_8U || grey.depth() == CV_16U),
                   "otsu_threshold takes one channel of 8 or 16 bits");
  return otsu_from_histogram(histogram(grey));
}

namespace {

double otsu_from_histogram(const std::vector<double>& h) {
  double total = 0.0;
  double sum_all = 0.0;
  for (std::size_t v = 0; v < h.size(); ++v) {
    total += h[v];
    sum_all += static_cast<double>(v) * h[v];
  }
  if (total == 0.0) return 0.0;
  double w0 = 0.0;
  double sum0 = 0.0;
  double best = -1.0;
  std::size_t lo = 0;
  std::size_t hi = 0;
  bool in_run = false;
  std::size_t single = 0;
  for (std::size_t t = 0; t < h.size(); ++t) {
    if (h[t] > 0) single = t;
    w0 += h[t];
    sum0 += static_cast<double>(t) * h[t];
    if (w0 == 0.0) continue;
    const double w1 = total - w0;
    if (w1 == 0.0) break;
    const double d = sum0 / w0 - (sum_all - sum0) / w1;
    const double between = w0 * w1 * d * d;
    // Over empty bins the sums do not change, so `between` repeats exactly: that is the run of
    // equivalent thresholds whose middle we return.
    if (between > best) {
      best = between;
      lo = hi = t;
      in_run = true;
    } else if (in_run && h[t] == 0.0) {
      hi = t;
    } else {
      in_run = false;
    }
  }
  if (best < 0.0) return static_cast<double>(single);  // one grey value only
  return 0.5 * static_cast<double>(lo + hi);
}

}  // namespace

namespace detail {

double segment_into(const cv::Mat& grey_region,
                    const ExtractOptions& o,
                    cv::Mat& filtered,
                    cv::Mat& heavy,
                    double& contrast) {
  FINGERING_ASSERT(grey_region.channels() == 1 &&
                       (grey_region.depth() == CV_8U || grey_region.depth() == CV_16U),
                   "segment takes one channel of 8 or 16 bits");
  cv::Mat src = grey_region;
  if (o.prefilter == PreFilter::kMedian) {
    cv::medianBlur(grey_region, filtered, o.prefilter_px);
    src = filtered;
  } else if (o.prefilter == PreFilter::kGaussian) {
    cv::GaussianBlur(grey_region,
                     filtered,
                     cv::Size(o.prefilter_px, o.prefilter_px),
                     0.0,
                     0.0,
                     cv::BORDER_REPLICATE);
    src = filtered;
  }
  double level = 0.0;
  if (o.threshold == ThresholdMethod::kAdaptive) {
    level = threshold_adaptive(src, o, heavy, contrast);
  } else {
    const std::vector<double> h = histogram(src);
    level = o.threshold == ThresholdMethod::kOtsu ? otsu_from_histogram(h) : o.fixed_level;
    contrast = contrast_from_histogram(h, level);
    threshold_global(src, level, o.heavy, heavy);
  }
  // Opening removes heavy specks (highlights in the light phase), closing fills light gaps
  // between heavy grains. Morphology's default border value leaves the region edges alone.
  if (o.open_px > 0) {
    const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(o.open_px, o.open_px));
    cv::morphologyEx(heavy, heavy, cv::MORPH_OPEN, k);
  }
  if (o.close_px > 0) {
    const cv::Mat k =
        cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(o.close_px, o.close_px));
    cv::morphologyEx(heavy, heavy, cv::MORPH_CLOSE, k);
  }
  return level;
}

}  // namespace detail

Segmentation segment(const cv::Mat& grey_region, const ExtractOptions& o) {
  Segmentation seg;
  cv::Mat filtered;
  seg.threshold = detail::segment_into(grey_region, o, filtered, seg.heavy, seg.contrast);
  return seg;
}

}  // namespace fingering::imaging
