#include "fingering/imaging/frame_source.hpp"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <mutex>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <system_error>

#include "fingering/core/error.hpp"
#include "fingering/core/natural_sort.hpp"
#include "fingering/core/stderr_capture.hpp"
#include "jpeg_decode.hpp"

namespace fingering::imaging {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) {
    return static_cast<char>(std::tolower(c));
  });
  return s;
}

std::string size_text(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height) + " px";
}

std::string depth_text(int depth) {
  switch (depth) {
    case CV_8U:
      return "8-bit";
    case CV_16U:
      return "16-bit";
    case CV_8S:
      return "8-bit signed";
    case CV_16S:
      return "16-bit signed";
    case CV_32S:
      return "32-bit integer";
    case CV_32F:
      return "32-bit float";
    case CV_64F:
      return "64-bit float";
    default:
      return "depth " + std::to_string(depth);
  }
}

void check_selection(const FrameSelection& sel) {
  if (sel.step == 0) throw InputError(sel.names.step + ": expected an integer >= 1, got 0");
  if (sel.stop <= sel.start) {
    throw InputError(sel.names.stop + " " + std::to_string(sel.stop) + ": must be greater than " +
                     sel.names.start + " " + std::to_string(sel.start));
  }
}

std::uint32_t be32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

// libpng reports a truncated or corrupted PNG by printing "libpng error: ..." to stderr before
// OpenCV returns an empty image, and it decodes in parallel worker threads, where stderr cannot
// be captured (StderrCapture is process-wide). So walk the chunks first: signature, every
// chunk's length within the file and its CRC, IHDR first and IEND last. A file that passes has
// intact bytes, which is what a short copy or a flipped byte breaks. Returns "" or the reason;
// "" also for content that is no PNG at all (imdecode goes by content, not by the name).
std::string png_structure_error(const std::vector<std::uint8_t>& b) {
  static constexpr std::uint8_t kSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (b.size() < 8 || !std::equal(kSig, kSig + 8, b.begin())) return {};
  std::size_t at = 8;
  bool first = true;
  while (at < b.size()) {
    if (b.size() - at < 12)
      return "truncated PNG (a chunk header runs past the end at byte " + std::to_string(at) + ")";
    const std::uint32_t len = be32(&b[at]);
    const std::string type(reinterpret_cast<const char*>(&b[at + 4]), 4);
    if (len > b.size() - at - 12) {
      return "truncated PNG (chunk " + type + " at byte " + std::to_string(at) +
             " runs past the end of the file)";
    }
    const auto crc = static_cast<std::uint32_t>(
        crc32(crc32(0L, Z_NULL, 0), &b[at + 4], static_cast<uInt>(len + 4)));
    if (crc != be32(&b[at + 8 + len])) {
      return "corrupt PNG (CRC error in chunk " + type + " at byte " + std::to_string(at) + ")";
    }
    if (first && type != "IHDR") return "corrupt PNG (first chunk is " + type + ", not IHDR)";
    first = false;
    if (type == "IEND") return {};
    at += 12 + len;
  }
  return "truncated PNG (no IEND chunk)";
}

// OpenCV's own log lines (videoio backend probing, "global cap.cpp ... VIDEOIO(FFMPEG) ...")
// are off: our errors say what failed. OpenCV's logger is process-wide; set it once.
void silence_opencv_log() {
  static std::once_flag once;
  std::call_once(once,
                 [] { cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT); });
}

}  // namespace

bool is_image_file(const std::filesystem::path& file) {
  const std::string ext = lower(file.extension().string());
  return ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".jpg" || ext == ".jpeg" ||
         ext == ".bmp";
}

cv::Mat to_grey(const cv::Mat& image, const std::string& what) {
  if (image.depth() != CV_8U && image.depth() != CV_16U) {
    throw InputError(what + ": unsupported pixel type " + depth_text(image.depth()) +
                     " (expected 8- or 16-bit unsigned)");
  }
  switch (image.channels()) {
    case 1:
      return image;
    case 3: {
      cv::Mat grey;
      cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
      return grey;
    }
    case 4: {
      cv::Mat grey;
      cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
      return grey;
    }
    case 2: {
      // Grey + alpha (PNG "LA"): keep the grey plane.
      cv::Mat grey;
      cv::extractChannel(image, grey, 0);
      return grey;
    }
    default:
      throw InputError(what + ": unsupported image with " + std::to_string(image.channels()) +
                       " channels (expected grey or colour)");
  }
}

cv::Mat decode_frame(const std::filesystem::path& file) {
  const std::string what = file.string() + ": cannot decode image";
  std::vector<std::uint8_t> bytes;
  {
    std::ifstream in(file, std::ios::binary | std::ios::ate);
    if (!in) throw InputError(what);
    const std::streamoff size = in.tellg();
    if (size <= 0) throw InputError(what);
    bytes.resize(static_cast<std::size_t>(size));
    in.seekg(0);
    if (!in.read(reinterpret_cast<char*>(bytes.data()), size)) throw InputError(what);
  }
  // libjpeg decodes a truncated file without an error (it fills the rest with grey and prints a
  // warning), so check for the end-of-image marker FF D9 near the end (padding may follow it).
  const std::string ext = lower(file.extension().string());
  if (ext == ".jpg" || ext == ".jpeg") {
    bool eoi = false;
    const std::size_t from = bytes.size() > 64 ? bytes.size() - 64 : 0;
    for (std::size_t i = from; i + 1 < bytes.size(); ++i) {
      if (bytes[i] == 0xFF && bytes[i + 1] == 0xD9) eoi = true;
    }
    if (!eoi) throw InputError(what + " (truncated JPEG)");
  }
  if (const std::string bad = png_structure_error(bytes); !bad.empty()) {
    throw InputError(what + " (" + bad + ")");
  }
  cv::Mat image;
  if (bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF) {
    // JPEG content: libjpeg with our error manager (jpeg_decode.hpp), so its warnings about
    // corrupt data fail this frame instead of reaching stderr.
    std::string problem;
    image = detail::decode_jpeg(bytes, problem);
    if (!problem.empty()) throw InputError(what + " (corrupt JPEG: " + problem + ")");
  }
  if (image.empty()) {
    try {
      image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception&) {
      image.release();  // some codecs throw on truncated data instead of returning empty
    }
  }
  if (image.empty()) throw InputError(what);
  return to_grey(image, file.string());
}

namespace {

bool is_tiff_content(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  char head[4] = {};
  if (!in.read(head, 4)) return false;
  return std::memcmp(head, "II*\0", 4) == 0 || std::memcmp(head, "MM\0*", 4) == 0;
}

}  // namespace

std::size_t tiff_page_count(const std::filesystem::path& file) {
  if (!is_tiff_content(file)) return 0;
  silence_opencv_log();
  std::size_t n = 0;
  try {
    n = cv::imcount(file.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    n = 0;
  }
  if (n == 0) throw InputError(file.string() + ": cannot read TIFF pages (corrupt TIFF?)");
  return n;
}

cv::Mat decode_tiff_page(const std::filesystem::path& file, std::size_t page) {
  const std::string what = file.string() + " page " + std::to_string(page);
  silence_opencv_log();
  std::vector<cv::Mat> pages;
  bool ok = false;
  try {
    ok = cv::imreadmulti(file.string(), pages, static_cast<int>(page), 1, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok || pages.size() != 1 || pages[0].empty()) {
    throw InputError(what + ": cannot decode image");
  }
  return to_grey(pages[0], what);
}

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
