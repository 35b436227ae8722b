#pragma once
// Private: JPEG decoding through libjpeg with our own error manager. OpenCV's decoder lets
// libjpeg print its warnings ("Corrupt JPEG data: 194 extraneous bytes before marker 0xd9") to
// stderr from whatever thread decodes, and returns the image as if nothing happened; here a
// warning or an error is the message of a failed decode instead, per call, so frames can still
// be decoded in parallel.
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace fingering::imaging::detail {

/// Grey (1 component) or BGR (3 components) CV_8U image. On any libjpeg error or warning returns
/// an empty Mat and sets `problem` to libjpeg's text. Returns an empty Mat with an empty
/// `problem` for JPEGs this path does not handle (CMYK), which the caller leaves to OpenCV.
cv::Mat decode_jpeg(const std::vector<std::uint8_t>& bytes, std::string& problem);

}  // namespace fingering::imaging::detail
