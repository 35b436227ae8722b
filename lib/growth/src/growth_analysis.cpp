#include "fingering/growth/growth_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"

namespace fingering::growth {

std::vector<std::size_t> GrowthAnalysis::kc_neighbours() const {
  std::vector<std::size_t> out;
  if (!kc_index) return out;
  if (*kc_index > 0) out.push_back(*kc_index - 1);
  if (*kc_index + 1 < modes.size()) out.push_back(*kc_index + 1);
  return out;
}

GrowthAnalysis analyse_growth(const AmplitudeHistory& h,
                              const FitOptions& options,
                              std::optional<double> edge_end_s,
                              const std::string& edge_reason) {
  const std::size_t T = h.time_s.size();
  if (h.amplitude_m.size() != h.k_per_m.size()) {
    throw InputError("growth analysis: " + std::to_string(h.k_per_m.size()) + " wavenumbers but " +
                     std::to_string(h.amplitude_m.size()) + " amplitude series");
  }
  for (std::size_t i = 1; i < T; ++i) {
    if (!(h.time_s[i] > h.time_s[i - 1])) {
      throw InputError("growth analysis: times must increase strictly (sample " +
                       std::to_string(i) + " at " + number_text(h.time_s[i]) + " s)");
    }
  }
  for (std::size_t m = 0; m < h.amplitude_m.size(); ++m) {
    if (h.amplitude_m[m].size() != T) {
      throw InputError("growth analysis: mode " + std::to_string(m + 1) + " has " +
                       std::to_string(h.amplitude_m[m].size()) + " samples, expected " +
                       std::to_string(T));
    }
    for (double v : h.amplitude_m[m]) {
      if (!std::isfinite(v) || v < 0) {
        throw InputError("growth analysis: mode " + std::to_string(m + 1) +
                         " has a negative or non-finite amplitude");
      }
    }
  }

  GrowthAnalysis out;
  // The interface leaves the linear regime when its first mode reaches 0.4 lambda (the paper
  // bounds every fit by A < 0.4 lambda_c); from then on mode coupling feeds harmonics, which must
  // not be mistaken for fast-growing modes. It also ends where the interface nears the edge of
  // the analysed region (the front end's edge_end_s): the extraction clips there.
  std::optional<double> end = edge_end_s;
  if (edge_end_s)
    out.linear_end_reason = edge_reason.empty() ? "interface near the region edge" : edge_reason;
  for (std::size_t m = 0; m < h.k_per_m.size(); ++m) {
    const double limit = options.max_amplitude_per_wavelength / h.k_per_m[m];
    for (std::size_t t = 0; t < T; ++t) {
      if (h.amplitude_m[m][t] >= limit) {
        if (!end || h.time_s[t] < *end) {
          end = h.time_s[t];
          out.nonlinear_mode_index = m;
          out.linear_end_reason = "a mode reached the amplitude limit per wavelength";
        }
        break;
      }
    }
  }
  out.linear_end_s = end;
  // Two passes: the first finds each mode's plateau; the noise-only segments of all modes (the
  // plateaus of the modes that grew, the whole linear regime of the others) then give one pooled
  // time correlation of the noise, which the second pass uses as a floor for every mode.
  std::size_t end_index = T;
  if (end) {
    end_index = static_cast<std::size_t>(std::lower_bound(h.time_s.begin(), h.time_s.end(), *end) -
                                         h.time_s.begin());
  }
  // The noise power series: A^2, less the first pass's fitted power A0^2 e^{2nt} for a mode
  // that grew (its plateau ends where it rises out of the noise, and the rise left in would read
  // as a strong long-range correlation).
  std::vector<std::vector<double>> powers(h.k_per_m.size());
  std::vector<std::size_t> ends;
  for (std::size_t m = 0; m < h.k_per_m.size(); ++m) {
    const ModeFit first = fit_mode(h.time_s, h.amplitude_m[m], h.k_per_m[m], options, end);
    std::size_t e = end_index;
    if (first.status == ModeStatus::kGrew || first.reached_nonlinear) {
      e = static_cast<std::size_t>(
          std::lower_bound(h.time_s.begin(), h.time_s.end(), first.plateau_end_s) -
          h.time_s.begin());
    }
    powers[m].resize(T);
    for (std::size_t t = 0; t < T; ++t) {
      const double a = h.amplitude_m[m][t];
      const double signal = first.status == ModeStatus::kGrew
                                ? std::pow(first.a0_m * std::exp(first.n_per_s * h.time_s[t]), 2)
                                : 0.0;
      powers[m][t] = a * a - signal;
    }
    ends.push_back(e);
  }
  std::vector<std::span<const double>> series(powers.begin(), powers.end());
  out.noise_correlation = pooled_noise_correlation(h.time_s, series, ends, options.max_correlation);
  out.modes.reserve(h.k_per_m.size());
  for (std::size_t m = 0; m < h.k_per_m.size(); ++m) {
    out.modes.push_back(
        fit_mode(h.time_s, h.amplitude_m[m], h.k_per_m[m], options, end, out.noise_correlation));
  }
  for (std::size_t m = 0; m < out.modes.size(); ++m) {
    const auto& f = out.modes[m];
    if (f.status != ModeStatus::kGrew) continue;
    // Ranked by the lower end of n +- 2 s.e.: a rate known only roughly (a short or noisy
    // window, leakage from a neighbour) does not win by its noise.
    auto lower = [](const ModeFit& x) { return x.n_per_s - 2.0 * x.n_stderr_per_s; };
    if (!out.kc_index || lower(f) > lower(out.modes[*out.kc_index])) out.kc_index = m;
  }
  out.dominant_index.resize(T, 0);
  for (std::size_t t = 0; t < T; ++t) {
    double best = -1;
    for (std::size_t m = 0; m < h.amplitude_m.size(); ++m) {
      if (h.amplitude_m[m][t] > best) {
        best = h.amplitude_m[m][t];
        out.dominant_index[t] = m;
      }
    }
  }
  if (out.kc_index) {
    const auto& kc = out.modes[*out.kc_index];
    std::size_t in_window = 0, same = 0;
    std::set<std::size_t> dominant;
    std::vector<std::size_t> votes(h.k_per_m.size(), 0);
    for (std::size_t t = 0; t < T; ++t) {
      if (h.time_s[t] < kc.window_start_s || h.time_s[t] > kc.window_end_s) continue;
      ++in_window;
      dominant.insert(out.dominant_index[t]);
      ++votes[out.dominant_index[t]];
      if (out.dominant_index[t] == *out.kc_index) ++same;
    }
    if (in_window) {
      out.dominant_in_window_index =
          static_cast<std::size_t>(std::max_element(votes.begin(), votes.end()) - votes.begin());
      out.dominant_disagrees = *out.dominant_in_window_index != *out.kc_index;
    }
    out.dominant_is_kc_fraction =
        in_window ? static_cast<double>(same) / static_cast<double>(in_window) : 0.0;
    out.dominant_constant = dominant.size() == 1;
  }
  return out;
}

}  // namespace fingering::growth
