#pragma once
// SI inside the libraries; mm, mm^-1 and pixels exist only at the edges (CLI flags, file
// attributes), converted right there with these helpers.
//
// Wavenumbers: k is in cycles per length (the paper quotes mm^-1), lambda = 1/k, and every
// formula uses the angular wavenumber K = 2 pi k (rad/m).
#include <numbers>
#include <vector>

namespace fingering::units {

inline constexpr double kPi = std::numbers::pi;

constexpr double mm_to_m(double mm) { return mm * 1e-3; }
constexpr double m_to_mm(double m) { return m * 1e3; }
/// k in cycles/mm -> cycles/m
constexpr double per_mm_to_per_m(double k_per_mm) { return k_per_mm * 1e3; }
/// k in cycles/m -> cycles/mm
constexpr double per_m_to_per_mm(double k_per_m) { return k_per_m * 1e-3; }
/// cycles per length -> angular wavenumber (same length unit)
constexpr double angular(double k) { return 2.0 * kPi * k; }
/// angular wavenumber -> cycles per length
constexpr double cycles(double K) { return K / (2.0 * kPi); }

/// Element-wise m -> mm of any range of doubles (an std::vector, an Eigen vector), for writers.
template <class Range>
std::vector<double> m_to_mm(const Range& metres) {
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(metres.size()));
  for (const double v : metres) out.push_back(m_to_mm(v));
  return out;
}

}  // namespace fingering::units
