#include "fingering/growth/interface_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/core/units.hpp"
#include "fingering/theory/dispersion.hpp"
#include "fingering/theory/viscosity.hpp"

namespace fingering::growth {
namespace {

// Columns without an interface (all one phase, masked) are filled by linear interpolation between
// the nearest valid neighbours, so the spectrum sees a continuous profile; the count is reported.
std::size_t fill_invalid(const InterfaceHistory& h, std::size_t t, std::vector<double>& z) {
  const std::size_t N = h.columns();
  const double* row = h.row(t);
  z.assign(row, row + N);
  if (h.valid.empty()) return 0;
  std::vector<std::size_t> good;
  for (std::size_t i = 0; i < N; ++i) {
    if (h.is_valid(t, i)) good.push_back(i);
  }
  if (good.empty()) {
    throw InputError("interface at t = " + number_text(h.time_s[t]) +
                     " s: no column has an interface (all one phase?)");
  }
  std::size_t filled = 0;
  std::size_t g = 0;
  for (std::size_t i = 0; i < N; ++i) {
    if (h.is_valid(t, i)) continue;
    ++filled;
    while (g + 1 < good.size() && good[g + 1] < i) ++g;
    const std::size_t left = good[g];
    const std::size_t right = (g + 1 < good.size()) ? good[g + 1] : left;
    if (left > i || right == left) {
      z[i] = row[left > i ? left : right];
    } else {
      const double w = (h.x_m[i] - h.x_m[left]) / (h.x_m[right] - h.x_m[left]);
      z[i] = (1 - w) * row[left] + w * row[right];
    }
  }
  return filled;
}

// The first frame at which the interface nears the region's bottom (z = 0) or top, or leaves it
// (AnalysisOptions::edge_margin_fraction). The top is known only from columns that read "no heavy"
// (the extraction puts z at the top there); until one does, only the bottom and the count of
// columns without an interface are checked.
std::optional<double> edge_end(const InterfaceHistory& h, double fraction) {
  const std::size_t T = h.frames(), N = h.columns();
  if (T == 0 || N == 0 || !(fraction > 0)) return std::nullopt;
  auto invalid_count = [&](std::size_t t) {
    std::size_t c = 0;
    for (std::size_t i = 0; i < N; ++i) c += h.is_valid(t, i) ? 0 : 1;
    return c;
  };
  double mean0 = 0;
  std::size_t valid0 = 0;
  for (std::size_t i = 0; i < N; ++i) {
    if (h.is_valid(0, i)) {
      mean0 += h.row(0)[i];
      ++valid0;
    }
  }
  if (valid0 == 0) return std::nullopt;
  mean0 /= static_cast<double>(valid0);
  // The top: the largest z of a column without an interface above the mean (none: unknown).
  double top = -1;
  for (std::size_t t = 0; t < T; ++t) {
    for (std::size_t i = 0; i < N; ++i) {
      if (!h.is_valid(t, i) && h.row(t)[i] > mean0) top = std::max(top, h.row(t)[i]);
    }
  }
  const double bottom_limit = fraction * mean0;
  const double top_limit = top > mean0 ? top - fraction * (top - mean0) : 0;
  const std::size_t invalid0 = invalid_count(0);
  for (std::size_t t = 0; t < T; ++t) {
    if (invalid_count(t) > invalid0) return h.time_s[t];
    for (std::size_t i = 0; i < N; ++i) {
      if (!h.is_valid(t, i)) continue;
      const double z = h.row(t)[i];
      if (z < bottom_limit || (top > mean0 && z > top_limit)) return h.time_s[t];
    }
  }
  return std::nullopt;
}

}  // namespace

InterfaceAnalysis analyse_interfaces(const InterfaceHistory& h, const AnalysisOptions& o) {
  const std::size_t T = h.frames(), N = h.columns();
  if (T == 0) throw InputError("interface analysis: no frames to analyse");
  if (h.z_m.size() != T * N || (!h.valid.empty() && h.valid.size() != T * N)) {
    throw InputError("interface analysis: z(x,t) has the wrong size");
  }
  spectral::SpectrumOptions so = o.spectrum;
  if (o.auto_basis)
    so.basis = h.periodic_x ? spectral::Basis::kBoxModes : spectral::Basis::kWallModes;
  spectral::SpectrumAnalyzer analyzer(h.x_m, h.box_width_m, so);
  InterfaceAnalysis out;
  out.basis = so.basis;
  out.spectrum_description = analyzer.description();
  const auto& k_all = analyzer.k_per_m();
  std::size_t modes = k_all.size();
  if (o.max_k_per_m > 0) {
    modes = static_cast<std::size_t>(
        std::count_if(k_all.begin(), k_all.end(), [&](double k) { return k <= o.max_k_per_m; }));
  }
  out.spectra.time_s = h.time_s;
  out.spectra.k_per_m.assign(k_all.begin(), k_all.begin() + static_cast<std::ptrdiff_t>(modes));
  out.spectra.amplitude_m.assign(modes, std::vector<double>(T));
  out.spectra.cos_m.assign(modes, std::vector<double>(T));
  out.spectra.sin_m.assign(modes, std::vector<double>(T));
  out.mean_height_m.resize(T);
  out.filled_columns.resize(T);
  std::vector<double> z;
  for (std::size_t t = 0; t < T; ++t) {
    out.filled_columns[t] = fill_invalid(h, t, z);
    const auto s = analyzer.analyse(z);
    out.mean_height_m[t] = s.mean_m;
    for (std::size_t m = 0; m < modes; ++m) {
      out.spectra.amplitude_m[m][t] = s.amplitude_m[m];
      out.spectra.cos_m[m][t] = s.cos_m[m];
      out.spectra.sin_m[m][t] = s.sin_m[m];
    }
  }
  out.edge_end_s = edge_end(h, o.edge_margin_fraction);
  out.growth = analyse_growth(out.spectra,
                              o.fit,
                              out.edge_end_s,
                              "the interface nears the top or bottom of the region",
                              o.kc);
  out.dispersion = dispersion_data(out.growth);

  TheoryComparison& th = out.theory;
  if (!out.growth.kc()) {
    th.note = out.growth.kc_note.empty()
                  ? "no mode grew: no characteristic wavenumber, no viscosity"
                  : out.growth.kc_note + ": no k_c, no viscosity";
    return out;
  }
  th.available = true;
  const auto& kc = *out.growth.kc();
  th.lambda_c_m = 1.0 / kc.k_per_m;
  const double ratio = o.eta_fit.eta_ratio;
  th.eta_from_lambda_pa_s = theory::eta_from_lambda_eq12(o.bed, th.lambda_c_m, ratio).eta_light;
  {
    // lambda_c's resolution: the spacing of the analysed modes (the first k when alone).
    const auto& ks = out.spectra.k_per_m;
    const double dk = ks.size() > 1 ? ks[1] - ks[0] : ks[0];
    th.eta_from_lambda_stderr_pa_s =
        th.eta_from_lambda_pa_s * 1.5 * (dk / std::sqrt(12.0)) / kc.k_per_m;
  }
  th.at_eta_from_lambda = evaluate_eq8(
      out.dispersion, o.bed, th.eta_from_lambda_pa_s, ratio, o.eta_fit.min_relative_error);
  th.fitted = fit_eta_eq8(out.dispersion, o.bed, o.eta_fit);

  // The puzzle (docs/theory.md, "What the measured rates say").
  const double Kc = 2 * std::numbers::pi * kc.k_per_m;
  auto eq8 = [&](double eta_light, double K) {
    return theory::growth_rate(theory::Model::kEq8,
                               theory::with_viscosities(o.bed, ratio * eta_light, eta_light),
                               K)
        .n;
  };
  th.eq8_n_at_kc_eta_from_lambda_per_s = eq8(th.eta_from_lambda_pa_s, Kc);
  th.eq8_peak_at_kc_eta_pa_s = theory::eta_from_kc_eq8(o.bed, Kc, ratio).eta_light;
  th.eq8_peak_at_kc_n_max_per_s = eq8(th.eq8_peak_at_kc_eta_pa_s, Kc);
  th.g_eff_to_match_m_s2 = o.bed.g * std::pow(kc.n_per_s / th.eq8_peak_at_kc_n_max_per_s, 2);
  {
    char buf[600];
    std::snprintf(buf,
                  sizeof buf,
                  "Eq. (8) with eta = %.3g Pa s from lambda_c (Eq. 12) predicts n(k_c) = %.3g 1/s "
                  "against %.3g +- %.2g 1/s measured, and no eta can fix it: with Eq. (8)'s "
                  "fastest mode at k_c = %.4g 1/mm, n_max = %.4g 1/s for every eta and phi; "
                  "matching the measured rate would need an effective gravity of %.3g m/s^2",
                  th.eta_from_lambda_pa_s,
                  th.eq8_n_at_kc_eta_from_lambda_per_s,
                  kc.n_per_s,
                  kc.n_stderr_per_s,
                  units::per_m_to_per_mm(kc.k_per_m),
                  th.eq8_peak_at_kc_n_max_per_s,
                  th.g_eff_to_match_m_s2);
    th.puzzle = buf;
  }

  // Theory curves for figures, computed here so that writing results only stores them.
  const auto& sk = out.spectra.k_per_m;
  const double kmin = 0.5 * sk.front(), kmax = 1.5 * sk.back();
  constexpr std::size_t kCurve = 200;
  std::vector<double> K(kCurve);
  th.curve_k_per_m.resize(kCurve);
  for (std::size_t i = 0; i < kCurve; ++i) {
    th.curve_k_per_m[i] = kmin * std::pow(kmax / kmin, static_cast<double>(i) / (kCurve - 1));
    K[i] = 2 * std::numbers::pi * th.curve_k_per_m[i];
  }
  auto curve = [&](theory::Model m, double eta) {
    const theory::Bed b = theory::with_viscosities(o.bed, ratio * eta, eta);
    std::vector<double> n;
    for (const auto& r : theory::growth_rates(m, b, K)) n.push_back(r.n);
    return n;
  };
  th.curve_eq8_fit_n_per_s = curve(theory::Model::kEq8, th.fitted.eta_light_pa_s);
  th.curve_eq8_lambda_n_per_s = curve(theory::Model::kEq8, th.eta_from_lambda_pa_s);
  th.curve_chandrasekhar_fit_n_per_s =
      curve(theory::Model::kChandrasekhar, th.fitted.eta_light_pa_s);
  th.curve_inviscid_n_per_s = curve(theory::Model::kInviscid, 0.0);
  return out;
}

}  // namespace fingering::growth
