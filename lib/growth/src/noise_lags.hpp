#pragma once
// The pooled lag correlations under pooled_noise_correlation (gls.hpp), private to lib/growth:
// the onset's noise model (growth_analysis.cpp) tests the rates' model against the plateau's own
// frames with them.
#include <cstddef>
#include <span>
#include <vector>

#include "fingering/growth/gls.hpp"

namespace fingering::growth::detail {

/// The lag-1..kLags correlations of the detrended noise powers, pooled over the segments
/// power[i][0, ends[i]) of at least 8 samples, each weighted by its sum of squares; r empty when
/// there is none.
struct PooledLags {
  static constexpr std::size_t kLags = 6;
  std::vector<double> r;
  std::size_t mean_len = 0;      ///< the segments' mean length
  double samples = 0;            ///< their total length
  double effective_samples = 0;  ///< (sum w)^2 / sum (w^2 / b): Kish's count for the weights
};
PooledLags pooled_lags(std::span<const double> time_s,
                       const std::vector<std::span<const double>>& power,
                       const std::vector<std::size_t>& ends);

/// The (w, rho) fit of pooled_noise_correlation on given lags.
NoiseCorrelation noise_correlation_from_lags(const PooledLags& lags, double max_correlation);

/// (r_1 - E r_1) / sd(r_1) of the pooled lag-one estimate under `model` (corr(lag k) = w rho^k
/// of the noise, so W phi^k of its power, W = w^2, phi = rho^2): E from Eq. G3a at the segments'
/// mean length, the variance Bartlett's (1 + 2 sum_j (W phi^j)^2) / effective samples. 0 when
/// there are no lags.
double lag1_z(const PooledLags& lags, const NoiseCorrelation& model);

}  // namespace fingering::growth::detail
