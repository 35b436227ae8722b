#include "mode_classes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <vector>

#include "fingering/core/error.hpp"
#include "fingering/core/units.hpp"

namespace fingering::growth::detail {
namespace {

// Amplitude of mode m at the last sample of the linear regime (before end_index).
double amplitude_at_end(const AmplitudeHistory& h, std::size_t m, std::size_t end_index) {
  if (h.time_s.empty()) return 0;
  const std::size_t i = std::min(end_index, h.time_s.size()) - (end_index > 0 ? 1 : 0);
  return h.amplitude_m[m][i];
}

}  // namespace

// The k_c rules (docs/theory.md, "Which modes grew, k_c and the linear regime"), in order:
// harmonics, then late growth, then the band.
void classify_modes(const AmplitudeHistory& h,
                    std::size_t end_index,
                    const KcRules& rules,
                    GrowthAnalysis& out) {
  const std::size_t M = out.modes.size();
  out.roles.assign(M, ModeRole{});
  auto grew = [&](std::size_t m) { return out.modes[m].status == ModeStatus::kGrew; };
  std::vector<double> amp(M);
  for (std::size_t m = 0; m < M; ++m) amp[m] = amplitude_at_end(h, m, end_index);
  // The wavenumber resolution: the spacing of the analysed modes (the first k when alone).
  const auto& ks = h.k_per_m;
  const double dk = ks.size() > 1 ? ks[1] - ks[0] : (ks.empty() ? 0.0 : ks[0]);
  // 1. Harmonics: k_j = h k_i within one mode spacing and n_j = h n_i within the combined
  // error, i a larger-amplitude mode that grew (a_h ~ a_i^h grows at h n_i once a_i is
  // finite). Of several parents, the largest-amplitude one.
  for (std::size_t j = 0; j < M; ++j) {
    if (!grew(j)) continue;
    const ModeFit& fj = out.modes[j];
    for (std::size_t i = 0; i < M; ++i) {
      if (i == j || !grew(i) || !(amp[i] > amp[j])) continue;
      const ModeFit& fi = out.modes[i];
      for (int order = 2; order <= rules.max_harmonic_order; ++order) {
        const double ho = static_cast<double>(order);
        if (std::abs(fj.k_per_m - ho * fi.k_per_m) > dk * (1 + 1e-9)) continue;
        const double err = std::hypot(fj.n_stderr_per_s, ho * fi.n_stderr_per_s);
        if (std::abs(fj.n_per_s - ho * fi.n_per_s) > rules.harmonic_sigmas * err) continue;
        ModeRole& r = out.roles[j];
        if (!r.harmonic_of || amp[i] > amp[*r.harmonic_of]) {
          r.exclusion = KcExclusion::kHarmonic;
          r.harmonic_of = i;
          r.harmonic_order = order;
        }
      }
    }
  }
  // 2. Late: growth seen only in the last late_fraction of the linear regime (a short burst as
  // the interface nears the region's edge or the regime's end, not an independent mode).
  if (!h.time_s.empty()) {
    const double t0 = h.time_s.front();
    const double t1 = out.linear_end_s.value_or(h.time_s.back());
    const double late_from = t0 + (1.0 - rules.late_fraction) * (t1 - t0);
    for (std::size_t m = 0; m < M; ++m) {
      if (grew(m) && out.roles[m].exclusion == KcExclusion::kNone &&
          out.modes[m].window_start_s > late_from)
        out.roles[m].exclusion = KcExclusion::kLate;
    }
  }
  // 3. The band: the independent grown modes, in order of k, split where a gap exceeds a
  // factor band_gap_ratio in k; the band is the cluster holding the largest of them.
  std::vector<std::size_t> indep;
  for (std::size_t m = 0; m < M; ++m) {
    if (grew(m) && out.roles[m].exclusion == KcExclusion::kNone) indep.push_back(m);
  }
  std::sort(indep.begin(), indep.end(), [&](std::size_t a, std::size_t b) {
    return out.modes[a].k_per_m < out.modes[b].k_per_m;
  });
  if (indep.empty()) return;
  std::vector<std::size_t> cluster(indep.size(), 0);
  for (std::size_t q = 1; q < indep.size(); ++q) {
    const bool gap =
        out.modes[indep[q]].k_per_m > rules.band_gap_ratio * out.modes[indep[q - 1]].k_per_m;
    cluster[q] = cluster[q - 1] + (gap ? 1 : 0);
  }
  std::size_t largest = 0;
  for (std::size_t q = 1; q < indep.size(); ++q) {
    if (amp[indep[q]] > amp[indep[largest]]) largest = q;
  }
  out.band_k_per_m = {out.modes[indep.front()].k_per_m, out.modes[indep.back()].k_per_m};
  bool first = true;
  for (std::size_t q = 0; q < indep.size(); ++q) {
    if (cluster[q] != cluster[largest]) {
      out.roles[indep[q]].exclusion = KcExclusion::kOutsideBand;
      continue;
    }
    const double k = out.modes[indep[q]].k_per_m;
    if (first) out.band_k_per_m.first = k;
    out.band_k_per_m.second = k;
    first = false;
  }
}

// The interface's measurement noise per mode: the mean power A^2 over the linear regime of the
// modes above the band that did not grow (detection noise white in x has a flat spectrum, so it
// is the same in every mode; the median is robust to a stray harmonic or leakage), with the
// standard error of that median from the modes' spread.
// The detection error frozen in time at mode m over a plateau of b samples (Eq. G8): the mean
// coherent power R^2 = sum_j (xbar_j^2 - var xbar_j) (unbiased, negative values kept) of the
// rules.frozen_floor_modes modes nearest in k that did not grow, over the same samples with the
// same noise model `noise` (the plateau's, as the mode's own R^2), and the variance of that mean
// (their spread squared over their count). None below min_noise_modes.
steps::FrozenFloor frozen_floor(const AmplitudeHistory& h,
                                const GrowthAnalysis& g,
                                std::size_t m,
                                std::size_t b,
                                const NoiseCorrelation& noise,
                                const KcRules& rules) {
  std::vector<std::pair<double, std::size_t>> near;  // (|k - k_m|, mode)
  for (std::size_t j = 0; j < g.modes.size(); ++j) {
    const ModeFit& fj = g.modes[j];
    if (j == m || fj.status == ModeStatus::kGrew || fj.reached_nonlinear) continue;
    near.emplace_back(std::abs(fj.k_per_m - g.modes[m].k_per_m), j);
  }
  std::sort(near.begin(), near.end());
  near.resize(std::min(near.size(), rules.frozen_floor_modes));
  steps::FrozenFloor out;
  if (near.size() < std::max<std::size_t>(rules.min_noise_modes, 2)) return out;
  std::vector<double> power;
  for (const auto& [dk, j] : near) {
    const std::span<const double> sin_series =
        h.sin_m.empty() ? std::span<const double>() : std::span<const double>(h.sin_m[j]);
    power.push_back(steps::coherent_plateau(h.cos_m[j], sin_series, b, noise).mean_power_m2);
  }
  const auto P = static_cast<double>(power.size());
  double mean = 0, var = 0;
  for (double v : power) mean += v / P;
  for (double v : power) var += (v - mean) * (v - mean) / (P - 1);
  out.power_m2 = mean;
  out.power_var_m4 = var / P;
  out.modes = power.size();
  return out;
}

NoiseFloor noise_floor(const AmplitudeHistory& h,
                       std::size_t end_index,
                       const GrowthAnalysis& g,
                       const KcRules& rules) {
  NoiseFloor nf;
  double above = 0;
  bool any = false;
  for (std::size_t m = 0; m < g.modes.size(); ++m) {
    if (g.modes[m].status == ModeStatus::kGrew || g.modes[m].reached_nonlinear) {
      above = std::max(above, g.modes[m].k_per_m);
      any = true;
    }
  }
  if (!any) {
    nf.note = "no mode grew";
    return nf;
  }
  const std::size_t end = std::max<std::size_t>(1, std::min(end_index, h.time_s.size()));
  std::vector<double> powers;
  for (std::size_t m = 0; m < g.modes.size(); ++m) {
    if (!(g.modes[m].k_per_m > above) || g.modes[m].status == ModeStatus::kGrew) continue;
    double s = 0;
    for (std::size_t t = 0; t < end; ++t) s += h.amplitude_m[m][t] * h.amplitude_m[m][t];
    powers.push_back(s / static_cast<double>(end));
  }
  nf.modes = powers.size();
  if (powers.size() < rules.min_noise_modes) {
    nf.note = "fewer than " + std::to_string(rules.min_noise_modes) +
              " modes above the grown band: the measurement noise is not known and the plateau "
              "is used as measured";
    return nf;
  }
  std::sort(powers.begin(), powers.end());
  const std::size_t P = powers.size();
  nf.power_m2 = P % 2 ? powers[P / 2] : 0.5 * (powers[P / 2 - 1] + powers[P / 2]);
  double mean = 0, var = 0;
  for (double v : powers) mean += v / static_cast<double>(P);
  for (double v : powers) var += (v - mean) * (v - mean) / static_cast<double>(P - 1);
  // The median's standard error for a near-normal spread: sqrt(pi / 2) x that of the mean.
  nf.power_stderr_m2 = std::sqrt(std::numbers::pi / 2 * var / static_cast<double>(P));
  nf.known = true;
  return nf;
}

}  // namespace fingering::growth::detail
