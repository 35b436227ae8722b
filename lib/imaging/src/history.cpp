#include "fingering/imaging/history.hpp"

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>

#include "fingering/core/error.hpp"
#include "fingering/core/parallel.hpp"

namespace fingering::imaging {
namespace {

// What one frame contributes; heavy images never leave the worker.
struct FrameResult {
  bool ok = false;
  std::string error;  // InputError text when !ok
  Interface interface;
};

FrameResult process(InterfaceExtractor& extract,
                    const cv::Mat& grey,
                    const std::string& name,
                    bool first,
                    const HistoryOptions::Names& n) {
  const std::string check = "(check " + n.heavy + ", " + n.roi + " and the threshold)";
  FrameResult r;
  try {
    r.interface = extract(grey);
    const auto columns = r.interface.state.size();
    if (r.interface.status == FrameStatus::kNoInterface) {
      r.error = name + ": no interface found (the frame is all one phase; " + check.substr(1);
    } else if (first && 10 * r.interface.valid_columns < columns) {
      // A wrong heavy phase or a bad ROI leaves a few columns where highlights touch the top
      // row. Checked on the first frame only, where the interface still spans the bed: late
      // frames whose fingers leave the ROI lose columns legitimately (flagged and filled).
      r.error = name + ": an interface in only " + std::to_string(r.interface.valid_columns) +
                " of " + std::to_string(columns) + " columns of the first frame " + check;
    } else {
      r.ok = true;
    }
  } catch (const InputError& e) {
    r.error = name + ": " + e.what();
  }
  return r;
}

// One batch of frames: folder frames are decoded by the workers (`read` set), video frames
// arrive decoded (`grey` set), because a video decodes only front to back.
struct Item {
  std::function<cv::Mat()> read;
  cv::Mat grey;
  std::string name;
  double time_s = 0;
};

// The loop both sources share: batches run on the threads (core/parallel.hpp), results appended
// in frame order.
class Collector {
 public:
  Collector(const HistoryOptions& o, Progress* progress)
      : options_(o), threads_(std::max(1u, o.threads)), progress_(progress) {}

  void start(cv::Size frame, int depth) {
    extract_ = resolve_calibration(options_, frame, depth);
    extractors_.clear();
    for (unsigned t = 0; t < threads_; ++t) extractors_.emplace_back(*extract_);
    out_.calibration.px_per_m = extract_->px_per_m;
    out_.calibration.roi_px = resolve_roi(*extract_, frame);
    out_.calibration.wall_px = extract_->wall_px;
    out_.calibration.frame_width_px = frame.width;
    out_.calibration.frame_height_px = frame.height;
  }
  bool started() const { return extract_.has_value(); }
  std::size_t batch() const { return 4 * std::size_t{threads_}; }

  void run(std::vector<Item>& items) {
    std::vector<FrameResult> results(items.size());
    const std::size_t base = seen_;
    parallel_for(items.size(), threads_, [&](std::size_t i, unsigned w) {
      try {
        const cv::Mat grey = items[i].read ? items[i].read() : items[i].grey;
        results[i] = process(extractors_[w], grey, items[i].name, base + i == 0, options_.names);
      } catch (const InputError& e) {
        results[i].error = e.what();
      }
      if (progress_) progress_->advance();
    });
    seen_ += items.size();
    for (std::size_t i = 0; i < items.size(); ++i) append(items[i], results[i]);
    items.clear();
  }

  ExtractedHistory finish(const std::string& what) {
    if (progress_) progress_->finish();
    if (out_.history.frames() < 2) {
      throw InputError(what + ": " + std::to_string(out_.history.frames()) +
                       " usable frame(s); the growth analysis needs a time series");
    }
    return std::move(out_);
  }

 private:
  void append(const Item& item, FrameResult& fr) {
    if (!fr.ok) {
      if (!options_.skip_bad) {
        throw InputError(fr.error + " (pass " + options_.names.skip_bad +
                         " to leave such frames out)");
      }
      out_.warnings.push_back(fr.error);
      ++out_.skipped;
      return;
    }
    const auto& in = fr.interface;
    InterfaceHistory& h = out_.history;
    if (h.x_m.empty()) {
      h.x_m = in.x_m;
      h.box_width_m = in.box_width_m;
    }
    h.time_s.push_back(item.time_s);
    h.z_m.insert(h.z_m.end(), in.z_m.begin(), in.z_m.end());
    for (auto s : in.state) h.valid.push_back(s == ColumnState::kOk ? 1 : 0);
    out_.overhang.insert(out_.overhang.end(), in.overhang.begin(), in.overhang.end());
    out_.threshold.push_back(in.threshold);
    out_.overhang_columns.push_back(static_cast<double>(in.overhang_columns));
    out_.frame_files.push_back(item.name);
  }

  HistoryOptions options_;
  unsigned threads_;
  Progress* progress_;
  std::optional<ExtractOptions> extract_;
  std::vector<InterfaceExtractor> extractors_;
  std::size_t seen_ = 0;
  ExtractedHistory out_;
};

}  // namespace

ExtractOptions resolve_calibration(const HistoryOptions& options, cv::Size frame, int depth) {
  ExtractOptions o = options.extract;
  if (o.px_per_m > 0 && options.width_m > 0) {
    throw InputError(options.names.px_per_m + " and " + options.names.width +
                     ": give one calibration, not both");
  }
  if (options.width_m > 0) {
    const int roi_width = o.roi.width > 0 ? o.roi.width : frame.width;
    o.px_per_m = roi_width / options.width_m;
  } else if (!(o.px_per_m > 0)) {
    throw InputError(options.names.px_per_m + ": required (or " + options.names.width +
                     ", the physical wall-to-wall width)");
  }
  validate(o, frame, depth);
  return o;
}

ExtractedHistory extract_history(const FolderSource& source,
                                 const FrameClock& clock,
                                 const HistoryOptions& options,
                                 Progress* progress) {
  Collector c(options, progress);
  // The source has decoded its reference frame already: size and depth come from it.
  c.start(source.frame_size(), source.depth());
  std::vector<Item> items;
  for (std::size_t i = 0; i < source.size(); ++i) {
    Item it;
    it.read = [&source, i] { return source.read(i); };
    it.name = source.frame_name(i);  // absolute, so a report made elsewhere finds the frames
    it.time_s = clock.time_s(source.index(i));
    items.push_back(std::move(it));
    if (items.size() == c.batch()) c.run(items);
  }
  if (!items.empty()) c.run(items);
  return c.finish(source.is_stack() ? source.input().string()
                                    : source.path(0).parent_path().string());
}

ExtractedHistory extract_history(VideoReader& source,
                                 const FrameClock& clock,
                                 const HistoryOptions& options,
                                 Progress* progress) {
  Collector c(options, progress);
  std::vector<Item> items;
  cv::Mat grey;
  std::size_t index = 0;
  bool any = false;
  while (source.next(grey, index)) {
    if (!c.started()) c.start(grey.size(), grey.depth());
    any = true;
    Item it;
    it.grey = grey.clone();
    it.name = source.path().string() + " frame " + std::to_string(index);
    it.time_s = clock.time_s(index);
    items.push_back(std::move(it));
    if (items.size() == c.batch()) c.run(items);
  }
  if (!any) throw InputError(source.path().string() + ": no frames in the selection");
  if (!items.empty()) c.run(items);
  return c.finish(source.path().string());
}

std::size_t FrameInput::expected_frames() const {
  return folder ? folder->size() : video ? video->frame_count_hint() : 0;
}

FrameInput open_frames(const std::filesystem::path& input,
                       const FrameSelection& selection,
                       const TimeBase& time,
                       const VideoOptions& video) {
  if (time.fps && !time.timestamps.empty()) {
    throw InputError(time.names.fps + " and " + time.names.timestamps +
                     ": give one time base, not both");
  }
  FrameInput in;
  if (classify_source(input) != SourceKind::kVideo) {  // a folder or a TIFF stack
    in.folder.emplace(input, selection);
  } else {
    in.video = std::make_unique<VideoReader>(input, selection, video);
  }
  if (!time.timestamps.empty()) {
    in.clock = FrameClock::from_csv(time.timestamps, time.timestamps_column);
    if (in.folder) in.clock->require_frames(in.folder->total());
  } else if (time.fps) {
    in.clock = FrameClock::from_fps(*time.fps, time.names.fps);
  } else if (in.video && in.video->fps() > 0) {
    in.clock = FrameClock::from_fps(in.video->fps(), input.string() + ": the video's frame rate");
  } else {
    throw InputError(time.names.fps + ": required (or " + time.names.timestamps + " CSV)");
  }
  return in;
}

ExtractedHistory extract_history(FrameInput& input,
                                 const HistoryOptions& options,
                                 Progress* progress) {
  if (input.folder) return extract_history(*input.folder, *input.clock, options, progress);
  return extract_history(*input.video, *input.clock, options, progress);
}

}  // namespace fingering::imaging
