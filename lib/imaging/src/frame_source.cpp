#include "fingering/imaging/frame_source.hpp"

#include <algorithm>
#include <opencv2/videoio.hpp>
#include <system_error>

#include "fingering/core/error.hpp"
#include "fingering/core/natural_sort.hpp"
#include "fingering/core/stderr_capture.hpp"
#include "frame_decode.hpp"

namespace fingering::imaging {
namespace {

using detail::depth_text;
using detail::is_tiff_content;
using detail::silence_opencv_log;

std::string size_text(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height) + " px";
}

void check_selection(const FrameSelection& sel) {
  if (sel.step == 0) throw InputError(sel.names.step + ": expected an integer >= 1, got 0");
  if (sel.stop <= sel.start) {
    throw InputError(sel.names.stop + " " + std::to_string(sel.stop) + ": must be greater than " +
                     sel.names.start + " " + std::to_string(sel.start));
  }
}

}  // namespace

SourceKind classify_source(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return SourceKind::kFolder;
  if (!std::filesystem::exists(path, ec)) {
    throw InputError(path.string() + ": no such folder or video file");
  }
  // By content: a camera's stack may be named .tif, .tiff or anything else.
  if (is_tiff_content(path) && tiff_page_count(path) > 1) return SourceKind::kStack;
  if (is_image_file(path)) {
    throw InputError(path.string() + ": is a single image; pass the folder that holds the frames" +
                     (is_tiff_content(path) ? " (a TIFF stack has more than one page)" : ""));
  }
  return SourceKind::kVideo;
}

std::vector<std::filesystem::path> list_frame_files(const std::filesystem::path& folder) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    throw InputError(folder.string() + ": no such folder");
  }
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name.front() == '.') continue;  // hidden, e.g. AtomicOutput temp files
    if (!is_image_file(entry.path())) continue;
    if (!entry.is_regular_file(ec)) continue;  // follows symlinks
    files.push_back(entry.path());
  }
  if (ec) throw InputError(folder.string() + ": cannot list folder (" + ec.message() + ")");
  if (files.empty()) {
    throw InputError(folder.string() +
                     ": no image files (expected .png, .tif, .tiff, .jpg, .jpeg or .bmp)");
  }
  std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) {
    return natural_less(a.filename().string(), b.filename().string());
  });
  return files;
}

FolderSource::FolderSource(const std::filesystem::path& folder, const FrameSelection& selection)
    : input_(folder) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec) && std::filesystem::exists(folder, ec)) {
    const std::size_t pages = tiff_page_count(folder);
    if (pages == 0) throw InputError(folder.string() + ": not a folder of frames or a TIFF stack");
    files_.assign(pages, folder);
    stack_ = true;
  } else {
    files_ = list_frame_files(folder);
  }
  check_selection(selection);
  if (selection.start >= files_.size()) {
    throw InputError(selection.names.start + " " + std::to_string(selection.start) + ": the " +
                     (stack_ ? "stack" : "folder") + " '" + folder.string() + "' has only " +
                     std::to_string(files_.size()) + " frames (indices 0.." +
                     std::to_string(files_.size() - 1) + ")");
  }
  const std::size_t stop = std::min(selection.stop, files_.size());
  for (std::size_t i = selection.start; i < stop; i += selection.step) selected_.push_back(i);

  // The reference frame fixes size and depth. A corrupt first frame must not stop a run that
  // skips bad frames, so take the first selected frame that decodes; read() reports the others.
  std::string first_error;
  for (std::size_t i : selected_) {
    try {
      const cv::Mat grey = decode(i);
      reference_ = file_name(i);
      size_ = grey.size();
      depth_ = grey.depth();
      return;
    } catch (const InputError& e) {
      if (first_error.empty()) first_error = e.what();
    }
  }
  throw InputError(first_error + " (and no other selected frame decodes either)");
}

cv::Mat FolderSource::decode(std::size_t file_index) const {
  return stack_ ? decode_tiff_page(files_[file_index], file_index)
                : decode_frame(files_[file_index]);
}

std::string FolderSource::file_name(std::size_t file_index) const {
  return stack_ ? files_[file_index].string() + " page " + std::to_string(file_index)
                : files_[file_index].string();
}

std::string FolderSource::frame_name(std::size_t i) const {
  // Absolute, so a report made elsewhere can still find the frames.
  const std::string abs = std::filesystem::absolute(path(i)).lexically_normal().string();
  return stack_ ? abs + " page " + std::to_string(index(i)) : abs;
}

cv::Mat FolderSource::read(std::size_t i) const {
  const std::size_t k = index(i);
  cv::Mat grey = decode(k);
  const std::string name = file_name(k);
  const std::string like = stack_ ? reference_.string() : reference_.filename().string();
  if (grey.size() != size_) {
    throw InputError(name + ": frame is " + size_text(grey.size()) + ", expected " +
                     size_text(size_) + " like " + like);
  }
  if (grey.depth() != depth_) {
    throw InputError(name + ": frame is " + depth_text(grey.depth()) + ", expected " +
                     depth_text(depth_) + " like " + like);
  }
  return grey;
}

struct VideoReader::Impl {
  cv::VideoCapture capture;
};

VideoReader::VideoReader(const std::filesystem::path& file,
                         const FrameSelection& selection,
                         VideoOptions options)
    : impl_(std::make_unique<Impl>()), path_(file), selection_(selection), options_(options) {
  check_selection(selection);
  silence_opencv_log();
  // File backends only, FFmpeg first: CAP_ANY would also try camera backends (gPhoto2 probes
  // USB and leaks in libusb) and image-sequence patterns, each printing errors on failure.
  // GStreamer is not tried: FFmpeg reads every container it would, and GStreamer prints its
  // own warnings for every file it cannot play. What FFmpeg prints while probing is captured
  // and goes into our message.
  bool opened = false;
  std::string chatter;
  for (const int api : {static_cast<int>(cv::CAP_FFMPEG), static_cast<int>(cv::CAP_OPENCV_MJPEG)}) {
    StderrCapture quiet;
    try {
      opened = impl_->capture.open(file.string(), api) && impl_->capture.isOpened();
    } catch (const cv::Exception& e) {
      opened = false;
      if (chatter.empty()) chatter = e.err;
    }
    if (opened) break;
    if (chatter.empty()) chatter = quiet.text();
  }
  if (!opened) {
    throw InputError(file.string() + ": cannot open video (no OpenCV backend reads it" +
                     (chatter.empty() ? "" : ": " + chatter) + ")");
  }
  header_count_ = frame_count_hint();
}

VideoReader::~VideoReader() = default;

bool VideoReader::next(cv::Mat& grey, std::size_t& index) {
  // The stream ended. An error when it ended before the first selected frame, or before the
  // frame count the container's header gives (a truncated or corrupt file), unless
  // options_.allow_short (--skip-bad), which records where it stopped in truncated_at().
  const auto end_of_stream = [&](const std::string& chatter) {
    const std::string why = chatter.empty() ? "" : " (" + chatter + ")";
    if (position_ == 0) {
      throw InputError(path_.string() + ": cannot decode video frame 0" + why);
    }
    if (returned_ == 0) {
      throw InputError(selection_.names.start + " " + std::to_string(selection_.start) +
                       ": the video '" + path_.string() + "' has only " +
                       std::to_string(position_) + " frames" + why);
    }
    // FFmpeg derives the count from the duration for some containers, which can round by one.
    const bool short_of_header = header_count_ > 0 && position_ + 1 < header_count_;
    if (short_of_header) {
      if (!options_.allow_short) {
        throw InputError(path_.string() + ": decoding stopped at frame " +
                         std::to_string(position_) + " of the " + std::to_string(header_count_) +
                         " frames the container's header gives (truncated or corrupt video" +
                         (chatter.empty() ? "" : ": " + chatter) + "; " +
                         options_.allow_short_name + " analyses the " + std::to_string(position_) +
                         " frames before it)");
      }
      truncated_at_ = position_;
    }
    return false;
  };
  while (position_ < selection_.stop) {
    const bool wanted =
        position_ >= selection_.start && (position_ - selection_.start) % selection_.step == 0;
    cv::Mat frame;
    bool ok = false;
    std::string chatter;
    {
      // FFmpeg prints decode errors ("[h264 @ ...] ...") itself; only around the decode, so
      // that warnings of other threads still reach stderr.
      StderrCapture quiet;
      try {
        // grab() skips without converting the frame to BGR.
        ok = wanted ? impl_->capture.read(frame) && !frame.empty() : impl_->capture.grab();
      } catch (const cv::Exception& e) {
        ok = false;
        chatter = e.err;
      }
      if (!ok && chatter.empty()) chatter = quiet.text();
    }
    if (!ok) return end_of_stream(chatter);
    if (!wanted) {
      ++position_;
      continue;
    }
    const std::string what = path_.string() + " frame " + std::to_string(position_);
    cv::Mat g = to_grey(frame, what);
    if (size_.empty()) {
      size_ = g.size();
    } else if (g.size() != size_) {
      throw InputError(what + ": frame is " + size_text(g.size()) + ", expected " +
                       size_text(size_));
    }
    // VideoCapture reuses its buffer: hand out a copy the caller may keep.
    grey = (g.data == frame.data) ? g.clone() : g;
    index = position_++;
    ++returned_;
    return true;
  }
  return false;
}

double VideoReader::fps() const {
  const double f = impl_->capture.get(cv::CAP_PROP_FPS);
  return (f > 0.0 && f < 1e6) ? f : 0.0;
}

std::size_t VideoReader::frame_count_hint() const {
  const double n = impl_->capture.get(cv::CAP_PROP_FRAME_COUNT);
  return (n > 0.0 && n < 1e12) ? static_cast<std::size_t>(n) : 0;
}

}  // namespace fingering::imaging
