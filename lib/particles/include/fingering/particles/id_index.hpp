#pragma once
// Particle id -> index in a snapshot, for every module that matches rows by id (readers, contact
// checks, coarse-graining). DEM ids are usually 1..N, so a dense table is the common case (one
// array look-up); sparse ids fall back to a sorted array and binary search.
#include <algorithm>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace fingering::particles {

class IdIndex {
 public:
  /// Indexes `ids`. Returns the indices (first, second) of a duplicated id, if any.
  std::optional<std::pair<std::size_t, std::size_t>> build(const std::vector<std::int64_t>& ids) {
    dense_.clear();
    sorted_.clear();
    if (ids.empty()) {
      min_ = 0;
      return std::nullopt;
    }
    const auto [mn, mx] = std::minmax_element(ids.begin(), ids.end());
    min_ = *mn;
    const auto range = static_cast<std::uint64_t>(*mx) - static_cast<std::uint64_t>(*mn);
    if (range < 4 * static_cast<std::uint64_t>(ids.size()) + 1024) {
      dense_.assign(static_cast<std::size_t>(range) + 1, -1);
      for (std::size_t i = 0; i < ids.size(); ++i) {
        auto& slot = dense_[static_cast<std::size_t>(ids[i] - min_)];
        if (slot >= 0) return std::make_pair(static_cast<std::size_t>(slot), i);
        slot = static_cast<std::int64_t>(i);
      }
      return std::nullopt;
    }
    sorted_.resize(ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i) sorted_[i] = {ids[i], i};
    std::sort(sorted_.begin(), sorted_.end());
    for (std::size_t k = 1; k < sorted_.size(); ++k) {
      if (sorted_[k].first == sorted_[k - 1].first) {
        const auto a = std::min(sorted_[k].second, sorted_[k - 1].second);
        const auto b = std::max(sorted_[k].second, sorted_[k - 1].second);
        return std::make_pair(a, b);
      }
    }
    return std::nullopt;
  }

  /// Index of `id`, or -1.
  std::int64_t find(std::int64_t id) const {
    if (!dense_.empty()) {
      if (id < min_) return -1;
      const auto k = static_cast<std::uint64_t>(id - min_);
      return k < dense_.size() ? dense_[static_cast<std::size_t>(k)] : -1;
    }
    const auto it =
        std::lower_bound(sorted_.begin(), sorted_.end(), std::make_pair(id, std::size_t{0}));
    return it != sorted_.end() && it->first == id ? static_cast<std::int64_t>(it->second) : -1;
  }

 private:
  std::int64_t min_ = 0;
  std::vector<std::int64_t> dense_;
  std::vector<std::pair<std::int64_t, std::size_t>> sorted_;
};

}  // namespace fingering::particles
