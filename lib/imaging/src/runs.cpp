#include "runs.hpp"

#include <cstring>
#include <numeric>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace fingering::imaging::detail {
namespace {

// Bit i set where p[i] == 255, for 64 bytes.
inline std::uint64_t high_bits64(const std::uint8_t* p) {
#if defined(__SSE2__)
  std::uint64_t bits = 0;
  for (int k = 0; k < 4; ++k) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16 * k));
    bits |= static_cast<std::uint64_t>(static_cast<std::uint16_t>(_mm_movemask_epi8(v)))
            << (16 * k);
  }
  return bits;
#else
  std::uint64_t bits = 0;
  for (int i = 0; i < 64; ++i) bits |= static_cast<std::uint64_t>(p[i] >> 7) << i;
  return bits;
#endif
}

int find(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    auto& pi = parent[static_cast<std::size_t>(i)];
    pi = parent[static_cast<std::size_t>(pi)];  // path halving
    i = pi;
  }
  return i;
}

void unite(std::vector<int>& parent, int a, int b) {
  a = find(parent, a);
  b = find(parent, b);
  if (a == b) return;
  if (a < b) {
    parent[static_cast<std::size_t>(b)] = a;
  } else {
    parent[static_cast<std::size_t>(a)] = b;
  }
}

}  // namespace

void extract_runs(const cv::Mat& mask, RunSet& runs) {
  runs.rows = mask.rows;
  runs.cols = mask.cols;
  runs.start.clear();
  runs.end.clear();
  runs.row_begin.assign(static_cast<std::size_t>(mask.rows) + 1, 0);
  const int cols = mask.cols;
  for (int r = 0; r < mask.rows; ++r) {
    runs.row_begin[static_cast<std::size_t>(r)] = static_cast<int>(runs.start.size());
    const std::uint8_t* p = mask.ptr<std::uint8_t>(r);
    bool inside = false;
    int run_start = 0;
    const auto toggle = [&](int pos) {
      if (!inside) {
        run_start = pos;
      } else {
        runs.start.push_back(run_start);
        runs.end.push_back(pos);
      }
      inside = !inside;
    };
    int c = 0;
    // 64 pixels at a time: the transitions are the bits that differ from their left neighbour,
    // visited with count-trailing-zeros, so uniform stretches cost nothing per pixel.
    for (; c + 64 <= cols; c += 64) {
      const std::uint64_t bits = high_bits64(p + c);
      std::uint64_t t = bits ^ ((bits << 1) | (inside ? 1u : 0u));
      while (t != 0) {
        toggle(c + __builtin_ctzll(t));
        t &= t - 1;
      }
    }
    for (; c < cols; ++c) {
      if ((p[c] != 0) != inside) toggle(c);
    }
    if (inside) toggle(cols);
  }
  runs.row_begin[static_cast<std::size_t>(mask.rows)] = static_cast<int>(runs.start.size());
}

void complement_runs(const RunSet& in, const std::vector<std::uint8_t>& flagged, RunSet& out) {
  out.rows = in.rows;
  out.cols = in.cols;
  out.start.clear();
  out.end.clear();
  out.row_begin.assign(static_cast<std::size_t>(in.rows) + 1, 0);
  for (int r = 0; r < in.rows; ++r) {
    out.row_begin[static_cast<std::size_t>(r)] = static_cast<int>(out.start.size());
    int pos = 0;
    for (int k = in.row_begin[static_cast<std::size_t>(r)];
         k < in.row_begin[static_cast<std::size_t>(r) + 1];
         ++k) {
      const auto i = static_cast<std::size_t>(k);
      if (!flagged[i]) continue;
      if (in.start[i] > pos) {
        out.start.push_back(pos);
        out.end.push_back(in.start[i]);
      }
      pos = in.end[i];
    }
    if (pos < in.cols) {
      out.start.push_back(pos);
      out.end.push_back(in.cols);
    }
  }
  out.row_begin[static_cast<std::size_t>(in.rows)] = static_cast<int>(out.start.size());
}

void connected_to_row(const RunSet& runs,
                      int row,
                      bool eight,
                      std::vector<int>& parent,
                      std::vector<std::uint8_t>& flagged) {
  const std::size_t n = runs.size();
  parent.resize(n);
  std::iota(parent.begin(), parent.end(), 0);
  const int ext = eight ? 1 : 0;  // 8-connectivity also joins runs that touch diagonally
  for (int r = 1; r < runs.rows; ++r) {
    int i = runs.row_begin[static_cast<std::size_t>(r) - 1];
    const int i_end = runs.row_begin[static_cast<std::size_t>(r)];
    int j = i_end;
    const int j_end = runs.row_begin[static_cast<std::size_t>(r) + 1];
    while (i < i_end && j < j_end) {
      const auto a = static_cast<std::size_t>(i);
      const auto b = static_cast<std::size_t>(j);
      if (runs.end[a] + ext <= runs.start[b]) {
        ++i;
      } else if (runs.end[b] + ext <= runs.start[a]) {
        ++j;
      } else {
        unite(parent, i, j);
        // The run that ends first cannot touch anything further right in the other row.
        if (runs.end[a] < runs.end[b]) {
          ++i;
        } else {
          ++j;
        }
      }
    }
  }
  std::vector<std::uint8_t> root_flag(n, 0);
  for (int k = runs.row_begin[static_cast<std::size_t>(row)];
       k < runs.row_begin[static_cast<std::size_t>(row) + 1];
       ++k) {
    root_flag[static_cast<std::size_t>(find(parent, k))] = 1;
  }
  flagged.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    flagged[k] = root_flag[static_cast<std::size_t>(find(parent, static_cast<int>(k)))];
  }
}

void paint_runs(const RunSet& runs, const std::vector<std::uint8_t>& flagged, cv::Mat& mask) {
  mask.create(runs.rows, runs.cols, CV_8U);
  mask.setTo(0);
  for (int r = 0; r < runs.rows; ++r) {
    std::uint8_t* p = mask.ptr<std::uint8_t>(r);
    for (int k = runs.row_begin[static_cast<std::size_t>(r)];
         k < runs.row_begin[static_cast<std::size_t>(r) + 1];
         ++k) {
      const auto i = static_cast<std::size_t>(k);
      if (flagged[i]) {
        std::memset(p + runs.start[i], 255, static_cast<std::size_t>(runs.end[i] - runs.start[i]));
      }
    }
  }
}

}  // namespace fingering::imaging::detail
