#pragma once
// Private to lib/imaging: what frame_source.cpp (folders, stacks, video) shares with
// frame_decode.cpp (reading one image file or TIFF page).
#include <filesystem>
#include <string>

namespace fingering::imaging::detail {

/// "8-bit", "16-bit", ... for an OpenCV depth (CV_8U, CV_16U, ...), for messages.
std::string depth_text(int depth);

/// OpenCV's own log lines (videoio backend probing, "global cap.cpp ... VIDEOIO(FFMPEG) ...")
/// are off: our errors say what failed. OpenCV's logger is process-wide; set once.
void silence_opencv_log();

/// The file starts with a TIFF signature (II*\0 or MM\0*), whatever its name.
bool is_tiff_content(const std::filesystem::path& file);

}  // namespace fingering::imaging::detail
