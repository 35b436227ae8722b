#include "fingering/growth/growth_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>
#include <string>

#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/core/units.hpp"
#include "fingering/growth/mode_fit_steps.hpp"
#include "mode_classes.hpp"
#include "noise_lags.hpp"

namespace fingering::growth {

using detail::classify_modes;
using detail::frozen_floor;
using detail::noise_floor;

const char* kc_rule_description() {
  return "the fastest (by n - 2 s.e.) independent mode of the linear regime: not a harmonic (k = "
         "2 or 3 k_i with n = 2 or 3 n_i of a larger mode i, within one mode spacing and 2 s.e.), "
         "not grown only in the last fifth of the linear regime, inside the band of grown modes "
         "(docs/theory.md)";
}

std::string GrowthAnalysis::mode_label(std::size_t m) const {
  const ModeFit& f = modes[m];
  if (f.status != ModeStatus::kGrew || m >= roles.size()) return to_string(f.status);
  const ModeRole& r = roles[m];
  switch (r.exclusion) {
    case KcExclusion::kNone:
      return to_string(f.status);
    case KcExclusion::kHarmonic: {
      char buf[120];
      std::snprintf(buf,
                    sizeof buf,
                    "harmonic of k = %.4g 1/mm (h = %d)",
                    units::per_m_to_per_mm(modes[*r.harmonic_of].k_per_m),
                    r.harmonic_order);
      return buf;
    }
    case KcExclusion::kLate:
      return "late (growth only at the end of the linear regime)";
    case KcExclusion::kOutsideBand:
      return "grew (outside the band)";
  }
  return to_string(f.status);
}

bool GrowthAnalysis::independent(std::size_t m) const {
  if (modes[m].status != ModeStatus::kGrew) return false;
  if (m >= roles.size()) return true;
  return roles[m].exclusion == KcExclusion::kNone ||
         roles[m].exclusion == KcExclusion::kOutsideBand;
}

std::vector<std::size_t> GrowthAnalysis::kc_neighbours() const {
  std::vector<std::size_t> out;
  if (!kc_index) return out;
  if (*kc_index > 0) out.push_back(*kc_index - 1);
  if (*kc_index + 1 < modes.size()) out.push_back(*kc_index + 1);
  return out;
}

namespace {

// The amplitude history's shape and values, checked before any fit.
void check_history(const AmplitudeHistory& h) {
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

  const bool components = !h.cos_m.empty();
  if (components && (h.cos_m.size() != h.amplitude_m.size() ||
                     (!h.sin_m.empty() && h.sin_m.size() != h.amplitude_m.size()))) {
    throw InputError("growth analysis: the mode components do not match the amplitude series");
  }
  for (std::size_t m = 0; components && m < h.cos_m.size(); ++m) {
    if (h.cos_m[m].size() != T || (!h.sin_m.empty() && h.sin_m[m].size() != T)) {
      throw InputError("growth analysis: mode " + std::to_string(m + 1) +
                       " has components of the wrong length");
    }
  }
}

// The end of the linear regime: the first time a mode reaches the amplitude limit per wavelength,
// or the front end's edge_end_s if earlier (sets out.linear_end_s and its reason).
void find_linear_end(const AmplitudeHistory& h,
                     const FitOptions& options,
                     std::optional<double> edge_end_s,
                     const std::string& edge_reason,
                     GrowthAnalysis& out) {
  const std::size_t T = h.time_s.size();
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
}

// Fits every mode with the pooled noise correlation of all modes' noise-only segments;
// returns the index of the linear regime's end.
std::size_t fit_modes(const AmplitudeHistory& h, const FitOptions& options, GrowthAnalysis& out) {
  const std::size_t T = h.time_s.size();
  const std::optional<double> end = out.linear_end_s;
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
  return end_index;
}

// The onsets above the measurement noise of the modes that grew (exponential_fit.hpp, step 5),
// where the history has no mode components or the coherent plateau is switched off.
void onsets_above_noise_floor(const AmplitudeHistory& h,
                              std::size_t end_index,
                              const KcRules& rules,
                              GrowthAnalysis& out) {
  const bool components = !h.cos_m.empty();
  out.noise_floor = noise_floor(h, end_index, out, rules);
  for (ModeFit& f : out.modes) {
    if (f.status != ModeStatus::kGrew || !rules.onset_above_noise_floor ||
        (components && rules.onset_coherent_plateau)) {
      continue;
    }
    const steps::OnsetAboveNoise on =
        out.noise_floor.known
            ? steps::onset_above_noise(f, out.noise_floor.power_m2, out.noise_floor.power_stderr_m2)
            : steps::onset_above_noise(f, 0.0, 0.0);
    f.plateau_signal_m = on.plateau_signal_m;
    f.noise_floor_m = out.noise_floor.known ? std::sqrt(out.noise_floor.power_m2) : 0.0;
    f.onset_s = on.onset.onset_s;
    f.onset_stderr_s = on.onset.stderr_s;
    if (!on.resolved) {
      f.onset_note = "the plateau is within the measurement noise: the onset is an upper bound";
    }
  }
}

// The noise model (w, rho) of the onset of a mode whose plateau is [0, b). The rates' model
// (fit_modes) is pooled over the whole linear regime of the modes that did not grow, growth
// included; on rendered frames the detected interface's error drifts slowly there (the texture
// strained by the fingers) while over the plateau it is frozen plus white, and that drift (rho
// 0.84-0.98) left plateaus far above their noise unresolved (b / g < 8; docs/calibration.md,
// "Rendered frames"). So the same pooling is redone over the plateau's own frames (every mode's
// noise-only segment cut at b) and the rates' model is kept unless those frames reject it: their
// pooled lag-one correlation more than kRejectZ of its standard errors from what the rates'
// model predicts there. Not the plateau's own fit outright: a plateau of 12-50 frames cannot
// identify slow noise (AR(1) with tau 0.4-1 s fitted as white or weaker; resolved, those onsets
// were 0.2-0.3 s off and covered by 2 s.e. in 25-60 %, measured on the onset bench).
NoiseCorrelation plateau_noise_correlation(const AmplitudeHistory& h,
                                           const GrowthAnalysis& out,
                                           std::size_t end_index,
                                           std::size_t b,
                                           const FitOptions& options) {
  constexpr double kRejectZ = 3.0;
  const std::size_t T = h.time_s.size();
  std::vector<std::vector<double>> powers(out.modes.size());
  std::vector<std::size_t> ends;
  for (std::size_t j = 0; j < out.modes.size(); ++j) {
    const ModeFit& f = out.modes[j];
    const bool grew = f.status == ModeStatus::kGrew;
    std::size_t e = end_index;
    if (grew || f.reached_nonlinear) {
      e = static_cast<std::size_t>(
          std::lower_bound(h.time_s.begin(), h.time_s.end(), f.plateau_end_s) - h.time_s.begin());
    }
    e = std::min({e, b, T});
    powers[j].resize(e);
    for (std::size_t t = 0; t < e; ++t) {
      const double a = h.amplitude_m[j][t];
      const double signal = grew ? std::pow(f.a0_m * std::exp(f.n_per_s * h.time_s[t]), 2) : 0.0;
      powers[j][t] = a * a - signal;
    }
    ends.push_back(e);
  }
  std::vector<std::span<const double>> series(powers.begin(), powers.end());
  const detail::PooledLags lags = detail::pooled_lags(h.time_s, series, ends);
  if (lags.r.empty() || std::abs(detail::lag1_z(lags, out.noise_correlation)) <= kRejectZ)
    return out.noise_correlation;
  return detail::noise_correlation_from_lags(lags, options.max_correlation);
}

// The onsets on the coherent plateau (mode_fit_steps.hpp, coherent_plateau), each with the noise
// model of its own plateau's frames (plateau_noise_correlation).
void onsets_on_coherent_plateau(const AmplitudeHistory& h,
                                std::size_t end_index,
                                const FitOptions& options,
                                const KcRules& rules,
                                GrowthAnalysis& out) {
  const bool components = !h.cos_m.empty();
  for (std::size_t m = 0; components && rules.onset_coherent_plateau && m < out.modes.size(); ++m) {
    ModeFit& f = out.modes[m];
    if (f.status != ModeStatus::kGrew) continue;
    const std::size_t b = static_cast<std::size_t>(
        std::lower_bound(h.time_s.begin(), h.time_s.end(), f.plateau_end_s) - h.time_s.begin());
    const std::span<const double> sin_series =
        h.sin_m.empty() ? std::span<const double>() : std::span<const double>(h.sin_m[m]);
    std::vector<double> rise(b);
    for (std::size_t i = 0; i < b; ++i)
      rise[i] = std::pow(f.a0_m * std::exp(f.n_per_s * h.time_s[i]), 2);
    const NoiseCorrelation noise = plateau_noise_correlation(h, out, end_index, b, options);
    const steps::FrozenFloor floor =
        rules.onset_frozen_floor ? frozen_floor(h, out, m, b, noise, rules) : steps::FrozenFloor{};
    const steps::CoherentPlateau c =
        steps::coherent_plateau(h.cos_m[m], sin_series, b, noise, rise, floor);
    f.frozen_floor_m = std::sqrt(std::max(0.0, c.frozen_floor_m2));
    const steps::OnsetAboveNoise on = steps::onset_on_coherent_plateau(f, c);
    f.noise_floor_m = std::sqrt(std::max(0.0, c.noise_power_m2));
    f.plateau_signal_m = on.plateau_signal_m;
    f.onset_s = on.onset.onset_s;
    f.onset_stderr_s = on.onset.stderr_s;
    f.onset_note = on.resolved ? ""
                               : "the plateau's coherent part is within its noise: the onset is "
                                 "an upper bound";
  }
}

// k_c: the independent mode that grew with the largest n - 2 s.e.
void choose_kc(GrowthAnalysis& out) {
  std::size_t grew = 0;
  for (std::size_t m = 0; m < out.modes.size(); ++m) {
    const auto& f = out.modes[m];
    if (f.status != ModeStatus::kGrew) continue;
    ++grew;
    if (out.roles[m].exclusion != KcExclusion::kNone) continue;
    // Ranked by the lower end of n +- 2 s.e.: a rate known only roughly (a short or noisy
    // window, leakage from a neighbour) does not win by its noise.
    auto lower = [](const ModeFit& x) { return x.n_per_s - 2.0 * x.n_stderr_per_s; };
    if (!out.kc_index || lower(f) > lower(out.modes[*out.kc_index])) out.kc_index = m;
  }
  if (!out.kc_index && grew > 0) {
    out.kc_note = std::to_string(grew) +
                  " mode(s) grew, none an independent mode of the linear regime (harmonics or "
                  "growth only at the end of the linear regime)";
  }
}

// The largest mode at each time, and how k_c compares with it over its fit window.
void dominant_modes(const AmplitudeHistory& h, GrowthAnalysis& out) {
  const std::size_t T = h.time_s.size();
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
}

}  // namespace

GrowthAnalysis analyse_growth(const AmplitudeHistory& h,
                              const FitOptions& options,
                              std::optional<double> edge_end_s,
                              const std::string& edge_reason,
                              const KcRules& rules) {
  check_history(h);
  GrowthAnalysis out;
  find_linear_end(h, options, edge_end_s, edge_reason, out);
  const std::size_t end_index = fit_modes(h, options, out);
  classify_modes(h, end_index, rules, out);
  onsets_above_noise_floor(h, end_index, rules, out);
  onsets_on_coherent_plateau(h, end_index, options, rules, out);
  choose_kc(out);
  dominant_modes(h, out);
  return out;
}

}  // namespace fingering::growth
