#include "fingering/growth/interface_analysis.hpp"

#include <algorithm>
#include <cmath>

#include "fingering/core/error.hpp"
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
    throw InputError("interface at t = " + std::to_string(h.time_s[t]) +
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

}  // namespace

InterfaceAnalysis analyse_interfaces(const InterfaceHistory& h, const AnalysisOptions& o) {
  const std::size_t T = h.frames(), N = h.columns();
  if (T == 0) throw InputError("interface analysis: no frames to analyse");
  if (h.z_m.size() != T * N || (!h.valid.empty() && h.valid.size() != T * N)) {
    throw InputError("interface analysis: z(x,t) has the wrong size");
  }
  spectral::SpectrumAnalyzer analyzer(h.x_m, h.box_width_m, o.spectrum);
  InterfaceAnalysis out;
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
  out.mean_height_m.resize(T);
  out.filled_columns.resize(T);
  std::vector<double> z;
  for (std::size_t t = 0; t < T; ++t) {
    out.filled_columns[t] = fill_invalid(h, t, z);
    const auto s = analyzer.analyse(z);
    out.mean_height_m[t] = s.mean_m;
    for (std::size_t m = 0; m < modes; ++m) out.spectra.amplitude_m[m][t] = s.amplitude_m[m];
  }
  out.growth = analyse_growth(out.spectra, o.fit);
  out.dispersion = dispersion_data(out.growth);

  TheoryComparison& th = out.theory;
  if (!out.growth.kc()) {
    th.note = "no mode grew: no characteristic wavenumber, no viscosity";
    return out;
  }
  th.available = true;
  th.lambda_c_m = 1.0 / out.growth.kc()->k_per_m;
  const double ratio = o.eta_fit.eta_ratio;
  th.eta_from_lambda_pa_s = theory::eta_from_lambda_eq12(o.bed, th.lambda_c_m, ratio).eta_light;
  th.at_eta_from_lambda = evaluate_eq8(out.dispersion, o.bed, th.eta_from_lambda_pa_s, ratio,
                                       o.eta_fit.min_relative_error);
  th.fitted = fit_eta_eq8(out.dispersion, o.bed, o.eta_fit);
  return out;
}

}  // namespace fingering::growth
