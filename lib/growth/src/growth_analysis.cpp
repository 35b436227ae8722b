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

namespace fingering::growth {
namespace {

// Amplitude of mode m at the last sample of the linear regime (before end_index).
double amplitude_at_end(const AmplitudeHistory& h, std::size_t m, std::size_t end_index) {
  if (h.time_s.empty()) return 0;
  const std::size_t i = std::min(end_index, h.time_s.size()) - (end_index > 0 ? 1 : 0);
  return h.amplitude_m[m][i];
}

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
// rules.frozen_floor_modes modes nearest in k that did not grow, over the same samples, and the
// variance of that mean (their spread squared over their count). None below min_noise_modes.
steps::FrozenFloor frozen_floor(const AmplitudeHistory& h,
                                const GrowthAnalysis& g,
                                std::size_t m,
                                std::size_t b,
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
    power.push_back(
        steps::coherent_plateau(h.cos_m[j], sin_series, b, g.noise_correlation).mean_power_m2);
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

}  // namespace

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

GrowthAnalysis analyse_growth(const AmplitudeHistory& h,
                              const FitOptions& options,
                              std::optional<double> edge_end_s,
                              const std::string& edge_reason,
                              const KcRules& rules) {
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
  classify_modes(h, end_index, rules, out);
  // The onsets above the measurement noise (exponential_fit.hpp, step 5).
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
  // The onsets on the coherent plateau (mode_fit_steps.hpp, coherent_plateau).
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
    const steps::FrozenFloor floor =
        rules.onset_frozen_floor ? frozen_floor(h, out, m, b, rules) : steps::FrozenFloor{};
    const steps::CoherentPlateau c =
        steps::coherent_plateau(h.cos_m[m], sin_series, b, out.noise_correlation, rise, floor);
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
