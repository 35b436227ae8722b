#pragma once
// Private: run-length connectivity for binary masks. A full-frame connected-component labelling
// (cv::connectedComponents) costs 1-3 ms per megapixel; the interface rules only need "which
// runs connect to the top (or bottom) row", which union-find over horizontal runs answers in a
// fraction of that: grain textures give ~10^5 runs per megapixel, not 10^6 pixels.
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace fingering::imaging::detail {

/// Horizontal runs [start, end) of one mask, row by row, left to right.
struct RunSet {
  std::vector<int> start;
  std::vector<int> end;
  std::vector<int> row_begin;  ///< runs of row r: [row_begin[r], row_begin[r + 1])
  int rows = 0;
  int cols = 0;
  std::size_t size() const { return start.size(); }
};

/// Runs of the 255-pixels of a CV_8U mask holding only 0 and 255.
void extract_runs(const cv::Mat& mask, RunSet& runs);

/// Runs of the pixels NOT covered by the runs of `in` whose flag is set (per row, the gaps
/// between the flagged runs).
void complement_runs(const RunSet& in, const std::vector<std::uint8_t>& flagged, RunSet& out);

/// Flags the runs connected to any run of row `row` (4- or 8-connectivity between rows).
/// `parent` is scratch for the union-find.
void connected_to_row(const RunSet& runs,
                      int row,
                      bool eight,
                      std::vector<int>& parent,
                      std::vector<std::uint8_t>& flagged);

/// Sets the pixels of the flagged runs to 255 in `mask` (created rows x cols, zeroed).
void paint_runs(const RunSet& runs, const std::vector<std::uint8_t>& flagged, cv::Mat& mask);

}  // namespace fingering::imaging::detail
