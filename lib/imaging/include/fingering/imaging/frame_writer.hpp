#pragma once
// Writing frame folders that FolderSource reads back: the file names (natural order is frame
// order) and one image file, encoded in memory and written atomically. Shared by the synthetic
// frames (`fingering synth frames`) and the rendered particle frames (`fingering render`), so
// both write the same names and encodings.
#include <cstddef>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

namespace fingering::imaging {

/// ".png", ".tiff", ".jpg" or ".bmp" for a format name; InputError "<what>: expected png, tiff,
/// jpg or bmp, got '<format>'" otherwise.
std::string frame_extension(const std::string& format, const std::string& what = "format");

/// "frame_0000.png", ...: at least 4 digits, more when `count` frames need them (> 10000).
std::string frame_file_name(std::size_t frame, std::size_t count, const std::string& format);

/// Encodes `image` (8- or 16-bit, one channel) in `format` (png at zlib level 1, tiff, jpg at
/// quality 95, bmp) and writes it to a temporary name beside `path`, renamed when complete
/// (core's AtomicOutput). InputError "<path>: cannot encode image" or "<path>: cannot write".
void write_frame_file(const std::filesystem::path& path,
                      const cv::Mat& image,
                      const std::string& format);

}  // namespace fingering::imaging
