// Heavy mask -> z(x): the paper's column rule and the connectivity-based robust rule.
#include "fingering/imaging/interface.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "fingering/core/error.hpp"
#include "runs.hpp"
#include "segment_impl.hpp"

namespace fingering::imaging {

struct InterfaceExtractor::Scratch {
  cv::Mat filtered, heavy, binary, light, light_open;
  detail::RunSet heavy_runs, other_runs;
  std::vector<int> parent;
  std::vector<std::uint8_t> top, bottom;
  std::vector<int> first, first_open, last_top;
};

namespace {

using Scratch = InterfaceExtractor::Scratch;

// Per column: first[c], the row of the first light pixel of the interface (rows when there is
// none), for the paper's rule: the first r >= 1 with heavy at r - 1 and light at r. A column
// without such a change but with heavy somewhere is heavy down to the bottom (kNoLight); a column
// without heavy has no interface in the ROI (first = 0, kNoHeavy).
void column_rule(const cv::Mat& heavy, std::vector<int>& first) {
  const int rows = heavy.rows;
  const int cols = heavy.cols;
  first.assign(static_cast<std::size_t>(cols), rows);
  std::vector<std::uint8_t> any_heavy(static_cast<std::size_t>(cols), 0);
  const std::uint8_t* row0 = heavy.ptr<std::uint8_t>(0);
  for (int c = 0; c < cols; ++c) any_heavy[static_cast<std::size_t>(c)] = row0[c];
  for (int r = 1; r < rows; ++r) {
    const std::uint8_t* m = heavy.ptr<std::uint8_t>(r);
    const std::uint8_t* above = heavy.ptr<std::uint8_t>(r - 1);
    for (int c = 0; c < cols; ++c) {
      const auto j = static_cast<std::size_t>(c);
      any_heavy[j] |= m[c];
      const bool change = above[c] != 0 && m[c] == 0;
      first[j] = (change && first[j] == rows) ? r : first[j];
    }
  }
  for (std::size_t j = 0; j < first.size(); ++j) {
    if (first[j] == rows && !any_heavy[j]) first[j] = 0;
  }
}

// Per column: the first row of the flagged runs (rows when none). Rows are visited top down
// and the scan stops once every column has its row.
void first_flagged_row(const detail::RunSet& runs,
                       const std::vector<std::uint8_t>& flagged,
                       std::vector<int>& first) {
  first.assign(static_cast<std::size_t>(runs.cols), runs.rows);
  std::size_t missing = first.size();
  for (int r = 0; r < runs.rows && missing > 0; ++r) {
    for (int k = runs.row_begin[static_cast<std::size_t>(r)];
         k < runs.row_begin[static_cast<std::size_t>(r) + 1];
         ++k) {
      const auto i = static_cast<std::size_t>(k);
      if (!flagged[i]) continue;
      for (int c = runs.start[i]; c < runs.end[i]; ++c) {
        auto& f = first[static_cast<std::size_t>(c)];
        if (f == runs.rows) {
          f = r;
          --missing;
        }
      }
    }
  }
}

// Per column: the first 255-pixel row of a mask (rows when none).
void first_set_row(const cv::Mat& mask, std::vector<int>& first) {
  first.assign(static_cast<std::size_t>(mask.cols), mask.rows);
  std::size_t missing = first.size();
  for (int r = 0; r < mask.rows && missing > 0; ++r) {
    const std::uint8_t* p = mask.ptr<std::uint8_t>(r);
    for (int c = 0; c < mask.cols; ++c) {
      auto& f = first[static_cast<std::size_t>(c)];
      if (p[c] != 0 && f == mask.rows) {
        f = r;
        --missing;
      }
    }
  }
}

// Per column: the last row of top-connected heavy that lies below `below[c]` (-1 when none).
// Rows are visited bottom up and only down to the highest `below`, since no pixel above it can
// be below its column's crossing: the work is the interface zone, not the heavy bulk.
void last_top_below(const detail::RunSet& runs,
                    const std::vector<std::uint8_t>& top,
                    const std::vector<int>& below,
                    std::vector<int>& last) {
  last.assign(static_cast<std::size_t>(runs.cols), -1);
  int highest = runs.rows;  // only columns with a crossing inside the ROI count
  for (int b : below) {
    if (b > 0 && b < runs.rows) highest = std::min(highest, b);
  }
  for (int r = runs.rows - 1; r > highest; --r) {
    for (int k = runs.row_begin[static_cast<std::size_t>(r)];
         k < runs.row_begin[static_cast<std::size_t>(r) + 1];
         ++k) {
      const auto i = static_cast<std::size_t>(k);
      if (!top[i]) continue;
      for (int c = runs.start[i]; c < runs.end[i]; ++c) {
        const auto j = static_cast<std::size_t>(c);
        if (last[j] < 0 && r > below[j] && below[j] > 0) last[j] = r;
      }
    }
  }
}

// `heavy`: CV_8U 0/255 over the analysed columns.
Interface assemble(const cv::Mat& heavy, const ExtractOptions& o, int roi_width, Scratch& s) {
  const int rows = heavy.rows;
  const int cols = heavy.cols;

  // Heavy connected (4-neighbours) to the top row: both rules need it for overhangs.
  detail::extract_runs(heavy, s.heavy_runs);
  detail::connected_to_row(s.heavy_runs, 0, false, s.parent, s.top);

  const std::vector<int>* overhang_ref = &s.first;
  if (o.rule == InterfaceRule::kAttached) {
    // The light phase below the interface: everything that is not top-connected heavy and is
    // connected (8-neighbours, the dual of the heavy 4-connectivity) to the bottom row. Light
    // holes inside the heavy phase and heavy specks or detached clusters in the light phase drop
    // out; z is the first pixel of this region scanning down.
    detail::complement_runs(s.heavy_runs, s.top, s.other_runs);
    detail::connected_to_row(s.other_runs, rows - 1, true, s.parent, s.bottom);
    first_flagged_row(s.other_runs, s.bottom, s.first);
    const int k = static_cast<int>(std::lround(o.overhang_min_m * o.px_per_m)) | 1;
    if (o.overhang_min_m > 0.0 && k >= 3) {
      // Overhangs count only below light that survives an opening with a k x k square.
      detail::paint_runs(s.other_runs, s.bottom, s.light);
      const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k));
      cv::morphologyEx(s.light, s.light_open, cv::MORPH_OPEN, kernel);
      first_set_row(s.light_open, s.first_open);
      overhang_ref = &s.first_open;
    }
  } else {
    column_rule(heavy, s.first);
  }
  last_top_below(s.heavy_runs, s.top, *overhang_ref, s.last_top);

  const double px = o.px_per_m;
  Interface f;
  f.box_width_m = roi_width / px;
  f.roi_height_m = rows / px;
  f.first_column_px = o.wall_px;
  const auto n = static_cast<std::size_t>(cols);
  f.x_m.resize(n);
  f.z_m.resize(n);
  f.z_deepest_m.resize(n);
  f.state.resize(n);
  f.overhang.assign(n, 0);
  for (std::size_t j = 0; j < n; ++j) {
    const int first = s.first[j];
    f.x_m[j] = (o.wall_px + static_cast<double>(j) + 0.5) / px;
    // z = (H - r) / px_per_m: the top edge of the first light pixel r (see the header).
    f.z_m[j] = (rows - first) / px;
    ColumnState state = ColumnState::kOk;
    if (first == rows) {
      state = ColumnState::kNoLight;
    } else if (first == 0) {
      state = ColumnState::kNoHeavy;
    }
    f.state[j] = state;
    int deepest = first;
    if (state == ColumnState::kOk && s.last_top[j] >= 0) {
      // Top-connected heavy below the crossing: heavy -> light -> heavy -> light.
      f.overhang[j] = 1;
      ++f.overhang_columns;
      deepest = std::max(first, s.last_top[j] + 1);
    }
    f.z_deepest_m[j] = (rows - deepest) / px;
    if (state == ColumnState::kOk) ++f.valid_columns;
  }
  f.status = f.valid_columns == n   ? FrameStatus::kOk
             : f.valid_columns == 0 ? FrameStatus::kNoInterface
                                    : FrameStatus::kPartial;
  return f;
}

}  // namespace

const char* to_string(ColumnState state) {
  switch (state) {
    case ColumnState::kOk:
      return "ok";
    case ColumnState::kNoHeavy:
      return "no heavy phase above the light one";
    case ColumnState::kNoLight:
      return "heavy phase down to the bottom";
  }
  return "?";
}

const char* to_string(FrameStatus status) {
  switch (status) {
    case FrameStatus::kOk:
      return "ok";
    case FrameStatus::kPartial:
      return "interface missing in some columns";
    case FrameStatus::kNoInterface:
      return "no interface found (the analysed region is all one phase, its grey levels do not "
             "separate into two phases, or the heavy phase is the other one)";
  }
  return "?";
}

Interface interface_from_mask(const cv::Mat& heavy_roi, const ExtractOptions& options) {
  FINGERING_ASSERT(heavy_roi.type() == CV_8UC1, "heavy mask must be CV_8UC1");
  validate(options, heavy_roi.size(), -1);
  const cv::Mat kept =
      heavy_roi(cv::Rect(options.wall_px, 0, heavy_roi.cols - 2 * options.wall_px, heavy_roi.rows));
  Scratch scratch;
  cv::compare(kept, 0, scratch.binary, cv::CMP_NE);  // any nonzero value is heavy -> 255
  return assemble(scratch.binary, options, heavy_roi.cols, scratch);
}

InterfaceExtractor::InterfaceExtractor(ExtractOptions options)
    : options_(std::move(options)), scratch_(std::make_unique<Scratch>()) {
  validate(options_, cv::Size(), -1);
}

InterfaceExtractor::~InterfaceExtractor() = default;
InterfaceExtractor::InterfaceExtractor(InterfaceExtractor&&) noexcept = default;
InterfaceExtractor& InterfaceExtractor::operator=(InterfaceExtractor&&) noexcept = default;

Interface InterfaceExtractor::operator()(const cv::Mat& grey) {
  if (grey.channels() != 1 || (grey.depth() != CV_8U && grey.depth() != CV_16U)) {
    throw InputError("frames must be one-channel 8- or 16-bit images");
  }
  validate(options_, grey.size(), grey.depth());
  const Roi roi = resolve_roi(options_, grey.size());
  const cv::Mat kept =
      grey(cv::Rect(roi.x + options_.wall_px, roi.y, roi.width - 2 * options_.wall_px, roi.height));
  double contrast = 0.0;
  const double level =
      detail::segment_into(kept, options_, scratch_->filtered, scratch_->heavy, contrast);
  Interface f = assemble(scratch_->heavy, options_, roi.width, *scratch_);
  f.threshold = level;
  f.contrast = contrast;
  if (contrast < options_.min_contrast) {
    // Any threshold splits a region of one phase; its columns would look valid but mean nothing.
    f.low_contrast = true;
    f.status = FrameStatus::kNoInterface;
  }
  return f;
}

Interface extract_interface(const cv::Mat& grey, const ExtractOptions& options) {
  InterfaceExtractor extractor(options);
  return extractor(grey);
}

}  // namespace fingering::imaging
