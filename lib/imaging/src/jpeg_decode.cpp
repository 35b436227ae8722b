#include "jpeg_decode.hpp"

#include <csetjmp>
#include <cstdio>
#include <type_traits>

// jpeglib.h needs FILE and size_t declared first.
#include <jpeglib.h>

namespace fingering::imaging::detail {
namespace {

// Standard layout (C members only), so the jpeg_error_mgr* libjpeg hands back converts to it.
struct ErrorManager {
  jpeg_error_mgr pub;  // first: libjpeg passes &pub, which we cast back
  std::jmp_buf jump;
  char text[JMSG_LENGTH_MAX];  // the first error or warning, "" when none
};

static_assert(std::is_standard_layout_v<ErrorManager>);

void on_error(j_common_ptr cinfo) {
  auto* err = reinterpret_cast<ErrorManager*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, err->text);
  std::longjmp(err->jump, 1);
}

// level < 0: a warning (corrupt data that libjpeg papers over); >= 0: trace messages.
void on_message(j_common_ptr cinfo, int level) {
  auto* err = reinterpret_cast<ErrorManager*>(cinfo->err);
  if (level < 0 && err->text[0] == '\0') (*cinfo->err->format_message)(cinfo, err->text);
}

void no_output(j_common_ptr) {}

// The setjmp lives here, with nothing but PODs and references to the caller's objects in this
// frame, so a longjmp back from libjpeg skips no destructor and leaves no value indeterminate.
// Returns 1 decoded, 0 error or warning (err.text), -1 not handled here.
int decode_into(const std::vector<std::uint8_t>& bytes,
                ErrorManager& err,
                std::vector<std::uint8_t>& pixels,
                int& width,
                int& height,
                int& channels) {
  jpeg_decompress_struct cinfo{};
  cinfo.err = jpeg_std_error(&err.pub);
  err.pub.error_exit = on_error;
  err.pub.emit_message = on_message;
  err.pub.output_message = no_output;
  if (setjmp(err.jump) != 0) {
    jpeg_destroy_decompress(&cinfo);
    return 0;
  }
  jpeg_create_decompress(&cinfo);
  jpeg_mem_src(&cinfo, bytes.data(), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&cinfo, TRUE);
  if (cinfo.num_components == 1) {
    cinfo.out_color_space = JCS_GRAYSCALE;
  } else if (cinfo.num_components == 3) {
    cinfo.out_color_space = JCS_EXT_BGR;  // libjpeg-turbo: OpenCV's channel order
  } else {
    jpeg_destroy_decompress(&cinfo);
    return -1;  // CMYK and others: OpenCV's decoder
  }
  jpeg_start_decompress(&cinfo);
  width = static_cast<int>(cinfo.output_width);
  height = static_cast<int>(cinfo.output_height);
  channels = cinfo.output_components;
  const std::size_t stride = static_cast<std::size_t>(width) * static_cast<std::size_t>(channels);
  pixels.resize(stride * static_cast<std::size_t>(height));
  while (cinfo.output_scanline < cinfo.output_height) {
    JSAMPROW row = pixels.data() + stride * cinfo.output_scanline;
    jpeg_read_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_decompress(&cinfo);
  jpeg_destroy_decompress(&cinfo);
  return err.text[0] == '\0' ? 1 : 0;  // a warning: the pixels are partly made up
}

}  // namespace

cv::Mat decode_jpeg(const std::vector<std::uint8_t>& bytes, std::string& problem) {
  problem.clear();
  ErrorManager err{};
  std::vector<std::uint8_t> pixels;
  int width = 0, height = 0, channels = 0;
  const int got = decode_into(bytes, err, pixels, width, height, channels);
  if (got < 0) return cv::Mat();
  if (got == 0) {
    problem = err.text[0] == '\0' ? "corrupt JPEG" : err.text;
    return cv::Mat();
  }
  return cv::Mat(height, width, channels == 1 ? CV_8UC1 : CV_8UC3, pixels.data()).clone();
}

}  // namespace fingering::imaging::detail
