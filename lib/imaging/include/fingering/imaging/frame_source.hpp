#pragma once
// Frame sources: a folder of still frames or a multi-page TIFF stack (as high-speed cameras save
// them; both random access, safe to decode in parallel), or one video file (sequential only,
// because cv::VideoCapture seeks unreliably in compressed streams).
//
// Every frame comes out as ONE channel, CV_8U or CV_16U. 16-bit frames stay 16-bit (no scaling),
// so thresholds are in the frame's own grey units (0..255 or 0..65535). Colour frames are
// converted to grey with cv::cvtColor (BGR -> Y weights 0.299 R + 0.587 G + 0.114 B).
//
// **Example** (the caller decodes in parallel and turns InputError into a warning with --skip-bad):
//   FolderSource src("frames/", {.start = 0, .stop = 500, .step = 2});
//   FrameClock clock = FrameClock::from_fps(50.0);
//   for (std::size_t i = 0; i < src.size(); ++i) {        // parallel-for is fine
//     cv::Mat grey = src.read(i);                          // throws "<path>: cannot decode image"
//     double t = clock.time_s(src.index(i));               // time of sorted-list index
//   }
#include <cstddef>
#include <filesystem>
#include <limits>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace fingering::imaging {

/// Which frames to use: indices start, start + step, ... strictly below stop (half-open, like a
/// Python slice). Indices count positions in the natural-sorted file list (folders) or frame
/// numbers from 0 (videos), so frame times stay right when frames are skipped.
struct FrameSelection {
  std::size_t start = 0;
  std::size_t stop = std::numeric_limits<std::size_t>::max();  ///< exclusive; max() = to the end
  std::size_t step = 1;                                        ///< >= 1
  /// How messages name the three bounds (the CLI passes its flags, e.g. "--start").
  struct Names {
    std::string start = "start", stop = "stop", step = "step";
  } names{};
};

/// True for .png .tif .tiff .jpg .jpeg .bmp, case-insensitive.
bool is_image_file(const std::filesystem::path& file);

/// Decodes one still frame (read whole, cv::imdecode with IMREAD_UNCHANGED) and converts it to
/// one channel. Throws InputError "<path>: cannot decode image" when the file is missing, empty,
/// unreadable or corrupt (a JPEG without its end-of-image marker, which libjpeg would silently
/// fill with grey, adds " (truncated JPEG)"), and "<path>: unsupported pixel type <t> (expected
/// 8- or 16-bit unsigned)" for float or signed images.
cv::Mat decode_frame(const std::filesystem::path& file);

/// Converts a decoded image with 1, 3 (BGR) or 4 (BGRA) channels of CV_8U/CV_16U to one channel
/// of the same depth. `what` names the image in errors.
cv::Mat to_grey(const cv::Mat& image, const std::string& what);

enum class SourceKind { kFolder, kStack, kVideo };

/// A folder is a kFolder source; a TIFF file (by content: "II*\0" or "MM\0*") with more than one
/// page a kStack; any other existing file is tried as a video, except a single still image
/// (InputError: pass the folder that holds the frames). Missing path: InputError.
SourceKind classify_source(const std::filesystem::path& path);

/// Pages of a TIFF file (cv::imcount), 0 for a file that is not TIFF by content. Throws
/// InputError "<path>: cannot read TIFF pages" for a TIFF that OpenCV cannot open.
std::size_t tiff_page_count(const std::filesystem::path& file);

/// Decodes page `page` (from 0) of a TIFF stack to one channel, like decode_frame. Throws
/// InputError "<path> page <n>: cannot decode image".
cv::Mat decode_tiff_page(const std::filesystem::path& file, std::size_t page);

/// The image files of one folder in natural name order (frame_2 before frame_10; hidden files
/// starting with '.' are skipped). Throws InputError when the folder is missing or holds no
/// image file.
std::vector<std::filesystem::path> list_frame_files(const std::filesystem::path& folder);

/// A folder of frames, or the pages of a multi-page TIFF stack, with random access. The
/// constructor lists and sorts the files (or counts the pages), applies the selection and decodes
/// the first decodable selected frame, whose size and depth every other frame must match. read()
/// is const and thread-safe (decode frame i in any order, from any thread). A stack's page i is
/// what frame i of a folder is: its index for FrameClock, one timestamp per page.
class FolderSource {
 public:
  /// `folder`: a folder of frames or a TIFF stack file (classify_source() says which). Throws
  /// InputError for an empty folder, an invalid or empty selection (naming --start, --stop or
  /// --step), or when no selected frame decodes (the first decode error).
  explicit FolderSource(const std::filesystem::path& folder, const FrameSelection& selection = {});

  std::size_t size() const { return selected_.size(); }  ///< selected frames
  std::size_t total() const { return files_.size(); }    ///< image files in the folder
  /// Index in the sorted list (what FrameClock::time_s wants) of selected frame i.
  std::size_t index(std::size_t i) const { return selected_.at(i); }
  /// The file of selected frame i (for a stack: the stack file).
  const std::filesystem::path& path(std::size_t i) const { return files_.at(selected_.at(i)); }
  /// Every file in sorted order (for a stack: the stack file once per page).
  const std::vector<std::filesystem::path>& all_files() const { return files_; }
  bool is_stack() const { return stack_; }
  /// What results name selected frame i by: its absolute path, or "<absolute stack> page <n>".
  std::string frame_name(std::size_t i) const;
  /// The folder, or the stack file.
  const std::filesystem::path& input() const { return input_; }

  cv::Size frame_size() const { return size_; }
  int depth() const { return depth_; }  ///< CV_8U or CV_16U
  /// The frame that fixed frame_size() and depth() (named in size-mismatch errors).
  const std::filesystem::path& reference() const { return reference_; }

  /// Decodes selected frame i to grey. Throws InputError "<path>: cannot decode image", or
  /// "<path>: frame is WxH px, expected W0xH0 px like <reference>" (or the same for bit depth).
  cv::Mat read(std::size_t i) const;

 private:
  std::vector<std::filesystem::path> files_;
  std::vector<std::size_t> selected_;
  std::filesystem::path reference_;
  std::filesystem::path input_;
  cv::Size size_;
  int depth_ = -1;
  bool stack_ = false;
  cv::Mat decode(std::size_t file_index) const;
  std::string file_name(std::size_t file_index) const;  // for messages
};

struct VideoOptions {
  /// A stream that ends before the frame count in the container's header (a truncated or
  /// corrupt file) is an InputError naming the frame where decoding stopped; with allow_short
  /// (the CLI's --skip-bad) next() just ends there and truncated_at() says where.
  bool allow_short = false;
  std::string allow_short_name = "allow_short";  ///< how messages name it (the CLI: "--skip-bad")
};

/// One video file read front to back (cv::VideoCapture with the FFmpeg backend, else OpenCV's
/// MJPEG reader; GStreamer is not tried). Sequential only: call next() from one thread; decode
/// work can still be handed to other threads after next() returns. What FFmpeg prints while
/// opening or decoding is captured (StderrCapture) and put into the error message instead of
/// reaching stderr, so next() must not run while other threads write to stderr.
class VideoReader {
 public:
  /// Throws InputError "<path>: cannot open video (...)" or for an invalid selection.
  explicit VideoReader(const std::filesystem::path& file,
                       const FrameSelection& selection = {},
                       VideoOptions options = {});
  ~VideoReader();
  VideoReader(const VideoReader&) = delete;
  VideoReader& operator=(const VideoReader&) = delete;

  /// Reads the next selected frame as grey; false at the end of the selection or of the stream.
  /// `index` is the frame number in the video (from 0). Throws InputError when the stream ends
  /// before the first selected frame ("--start N: the video ... has only M frames"), and
  /// "<path> frame <n>: frame is WxH px, expected ..." when the size changes mid-stream, and
  /// "<path>: decoding stopped at frame <n> of the <m> frames the container's header gives
  /// (...)" for a short stream unless VideoOptions::allow_short.
  bool next(cv::Mat& grey, std::size_t& index);

  /// With allow_short, after next() returned false: the frame number where decoding stopped
  /// short of the header's count (= the frames decoded), 0 when the stream was complete.
  std::size_t truncated_at() const { return truncated_at_; }
  /// Frames read from the stream so far (selected or skipped).
  std::size_t frames_decoded() const { return position_; }

  double fps() const;  ///< the container's frame rate, 0 when unknown
  std::size_t frame_count_hint()
      const;  ///< the container's frame count, 0 when unknown (may be inexact)
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;  // pimpl keeps opencv2/videoio.hpp out of this header
  std::filesystem::path path_;
  FrameSelection selection_;
  VideoOptions options_;
  std::size_t header_count_ = 0;  // frame_count_hint() at opening
  std::size_t truncated_at_ = 0;
  std::size_t position_ = 0;  // frame number of the next frame in the stream
  std::size_t returned_ = 0;  // selected frames handed out so far
  cv::Size size_;
};

/// Frame times in s. From a frame rate (t = index / fps) or from a CSV of timestamps: one time
/// per line and per frame of the full sorted list (not just the selected ones), blank lines
/// ignored, times strictly increasing. Either one column with an optional header line (a first
/// line that is not a number), or a table (fields separated by ',', ';' or tabs) whose header
/// row names its columns ("frame,time_s"): the time is the column named `column`, or else the
/// one column named time, t or timestamp; other columns are ignored. A unit suffix on the time
/// column's name (_s, _ms, _us, _ns) scales the times to s. Errors name "<csv>:<line>".
class FrameClock {
 public:
  /// Throws InputError "<what> <v>: expected a value in (0, 1e+06] frames/s (a camera frame
  /// rate)" for a rate that is not finite, not positive or above a million; `what` names where
  /// the rate came from (the CLI passes "--fps", or the video's path for its own rate).
  static FrameClock from_fps(double fps, const std::string& what = "fps");
  /// Throws InputError "<csv>:<line>: ..." for bad lines (a table without a header, no or
  /// several time columns, a row with another number of fields), or "<csv>: no timestamps".
  static FrameClock from_csv(const std::filesystem::path& csv, const std::string& column = "");

  /// Time of the frame with this index in the full sorted list / video. Throws InputError
  /// "<csv>: no timestamp for frame <index> (the file has <n>)".
  double time_s(std::size_t index) const;
  bool uses_timestamps() const { return !times_.empty(); }
  double fps() const { return fps_; }                  ///< 0 for a CSV clock
  std::size_t count() const { return times_.size(); }  ///< timestamps in the CSV, 0 for fps
  /// For a CSV clock: throws InputError "<csv>: <n> timestamps for <frames> frames" unless the
  /// counts match. No-op for an fps clock.
  void require_frames(std::size_t frames) const;

 private:
  FrameClock() = default;  // only the factories make clocks, so time_s never divides by 0
  double fps_ = 0.0;
  std::vector<double> times_;
  std::filesystem::path csv_;
};

}  // namespace fingering::imaging
