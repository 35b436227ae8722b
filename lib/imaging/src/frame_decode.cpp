// Reading one frame: an image file (checked for truncation and corruption before it is decoded,
// so the decoders never print to stderr) or one page of a TIFF stack, to one grey channel.
#include "frame_decode.hpp"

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
#include <vector>

#include "fingering/core/error.hpp"
#include "fingering/imaging/frame_source.hpp"
#include "jpeg_decode.hpp"

namespace fingering::imaging {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) {
    return static_cast<char>(std::tolower(c));
  });
  return s;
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

}  // namespace

namespace detail {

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

void silence_opencv_log() {
  static std::once_flag once;
  std::call_once(once,
                 [] { cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT); });
}

bool is_tiff_content(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  char head[4] = {};
  if (!in.read(head, 4)) return false;
  return std::memcmp(head, "II*\0", 4) == 0 || std::memcmp(head, "MM\0*", 4) == 0;
}

}  // namespace detail

using detail::depth_text;
using detail::is_tiff_content;
using detail::silence_opencv_log;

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

}  // namespace fingering::imaging
