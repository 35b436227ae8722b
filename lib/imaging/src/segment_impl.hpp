#pragma once
// Private: segmentation into caller-owned buffers (InterfaceExtractor reuses them per frame).
#include <opencv2/core.hpp>

#include "fingering/imaging/interface.hpp"

namespace fingering::imaging::detail {

/// segment() without allocations on repeated calls: fills `heavy` (CV_8U 0/255) and `contrast`
/// and returns the threshold; `filtered` holds the pre-filtered frame when a pre-filter is on.
double segment_into(const cv::Mat& grey_region,
                    const ExtractOptions& options,
                    cv::Mat& filtered,
                    cv::Mat& heavy,
                    double& contrast);

}  // namespace fingering::imaging::detail
