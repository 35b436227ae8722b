#pragma once
// The image front end's frame loop: every selected frame of a folder or a video decoded and its
// interface extracted on the toolkit's threads (core/parallel.hpp: OpenMP), results in frame
// order, at most a small batch of frames in memory; then z(x, t) for the shared analysis.
//
// **Example**:
//   FolderSource src("frames/");
//   HistoryOptions o;
//   o.extract.px_per_m = 2000;
//   o.threads = 2;
//   ExtractedHistory h = extract_history(src, FrameClock::from_fps(50), o);
//   growth::analyse_interfaces(h.history, ...);
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fingering/core/interface_history.hpp"
#include "fingering/core/progress.hpp"
#include "fingering/imaging/frame_source.hpp"
#include "fingering/imaging/interface.hpp"

namespace fingering::imaging {

struct HistoryOptions {
  /// Extraction; px_per_m may be 0 when width_m is given.
  ExtractOptions extract;
  /// Physical wall-to-wall width of the ROI, m: px_per_m = ROI width / width_m (the ROI
  /// defaults to the whole frame, whose size is known only once a frame is decoded). 0 = unused.
  double width_m = 0;
  /// Leave unusable frames out (each gets a warning) instead of stopping at the first.
  bool skip_bad = false;
  unsigned threads = 1;
  /// How messages name the settings above (the CLI passes its flags, e.g. "--px-per-mm").
  struct Names {
    std::string px_per_m = "px_per_m", width = "width_m", skip_bad = "skip_bad";
    std::string heavy = "heavy", roi = "roi";
  } names{};
};

/// The calibration that was used, for the results file (so figures read numbers, not flags).
struct Calibration {
  double px_per_m = 0;
  Roi roi_px;       ///< resolved: never 0 x 0
  int wall_px = 0;  ///< columns disregarded at each side wall
  int frame_width_px = 0, frame_height_px = 0;
};

struct ExtractedHistory {
  InterfaceHistory history;
  Calibration calibration;
  std::vector<std::string>
      frame_files;  ///< the frame behind each time (absolute paths, or "<video> frame N")
  std::vector<double> threshold;         ///< per used frame
  std::vector<double> overhang_columns;  ///< per used frame
  std::vector<std::uint8_t> overhang;    ///< T x N, 1 where the interface is multi-valued
  std::size_t skipped = 0;               ///< frames left out (skip_bad)
  std::vector<std::string> warnings;     ///< one per skipped frame: why
};

/// Throws InputError for the first unusable frame (no interface, an interface in under 10 % of
/// the columns of the first frame, a decode error), naming the frame, unless skip_bad; for an
/// empty selection; and for fewer than two usable frames.
ExtractedHistory extract_history(const FolderSource& source,
                                 const FrameClock& clock,
                                 const HistoryOptions& options,
                                 Progress* progress = nullptr);
ExtractedHistory extract_history(VideoReader& source,
                                 const FrameClock& clock,
                                 const HistoryOptions& options,
                                 Progress* progress = nullptr);

/// Where frame times come from: a frame rate, or a CSV of timestamps; neither: a video's own
/// rate.
struct TimeBase {
  std::optional<double> fps{};
  std::filesystem::path timestamps{};  ///< empty: none
  std::string timestamps_column{};     ///< the CSV's time column; empty: found by its name
  /// How messages name the two (the CLI passes its flags, "--fps" and "--timestamps").
  struct Names {
    std::string fps = "fps", timestamps = "timestamps";
  } names{};
};

/// A folder of frames or one video, opened with its clock.
struct FrameInput {
  std::optional<FolderSource> folder;
  std::unique_ptr<VideoReader> video;  ///< set when the input is not a folder
  std::optional<FrameClock> clock;     ///< always set by open_frames
  /// For a progress bar: the selected frames of a folder, the container's count of a video (0
  /// when unknown).
  std::size_t expected_frames() const;
};

/// Opens `input` (classify_source: a folder, else a video) with the selection, and its clock.
/// A timestamp CSV must have one time per file of a folder. Throws InputError for both an fps
/// and a CSV ("<fps> and <timestamps>: give one time base, not both"), for neither when the
/// input has no rate of its own ("<fps>: required (or <timestamps> CSV)"), and whatever the
/// sources and the clock throw.
FrameInput open_frames(const std::filesystem::path& input,
                       const FrameSelection& selection,
                       const TimeBase& time,
                       const VideoOptions& video = {});

/// extract_history of whichever source `input` holds, on its clock.
ExtractedHistory extract_history(FrameInput& input,
                                 const HistoryOptions& options,
                                 Progress* progress = nullptr);

/// ExtractOptions with the calibration resolved for a frame of this size (px_per_m from
/// width_m when that is given), validated (InputError naming the option).
ExtractOptions resolve_calibration(const HistoryOptions& options, cv::Size frame, int depth);

}  // namespace fingering::imaging
