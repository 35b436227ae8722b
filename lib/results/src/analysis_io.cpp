#include "fingering/results/analysis_io.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>

#include "fingering/core/units.hpp"
#include "fingering/core/version.hpp"

namespace fingering::results {
namespace {

using growth::ModeStatus;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> scaled(const std::vector<double>& v, double f) {
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i] * f;
  return out;
}

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

nlohmann::json number_or_null(bool ok, double v) {
  return ok && std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

std::string join_command_line(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) {
    if (!s.empty()) s += ' ';
    const bool plain = !a.empty() && a.find_first_of(" \t\"'\\$`*?;&|<>()") == std::string::npos;
    if (plain) {
      s += a;
    } else {
      s += '\'';
      for (char c : a) s += (c == '\'') ? std::string("'\\''") : std::string(1, c);
      s += '\'';
    }
  }
  return s;
}

Provenance stamped_provenance(const Provenance& p) {
  Provenance out = p;
  if (out.created_utc.empty()) out.created_utc = utc_now();
  return out;
}

void write_provenance(const Group& root, const Provenance& p) {
  root.attr("format", std::string("fingering-results"));
  root.attr("format_version", static_cast<std::int64_t>(kFormatVersion));
  root.attr("toolkit_version", std::string(kVersion));
  root.attr("kind", p.kind);
  root.attr("command_line", join_command_line(p.command_line));
  root.attr("created_utc", p.created_utc.empty() ? utc_now() : p.created_utc);
  root.attr("source_commit", p.source_commit);
  root.write_strings("inputs", p.inputs, "input files in analysis order");
  root.attr("parameters_json", p.parameters.dump());
}

nlohmann::json provenance_json(const Provenance& p) {
  return {{"toolkit_version", kVersion},
          {"command_line", join_command_line(p.command_line)},
          {"created_utc", p.created_utc},
          {"source_commit", p.source_commit}};
}

Group write_interface(const Group& root, const InterfaceHistory& h) {
  Group g = root.group("interface");
  g.attr("box_width_mm", units::m_to_mm(h.box_width_m));
  g.write("x_mm", scaled(h.x_m, 1e3), "mm", "column positions from the left wall");
  g.write("time_s", h.time_s, "s");
  g.write("z_mm",
          scaled(h.z_m, 1e3),
          h.frames(),
          h.columns(),
          "mm",
          "interface height above the bottom, [time, x]");
  std::vector<std::uint8_t> valid = h.valid;
  if (valid.empty()) valid.assign(h.frames() * h.columns(), 1);
  g.write("valid", valid, h.frames(), h.columns(), "1 where the column had an interface");
  return g;
}

namespace {

// /spectra: A(k, t) of the interface, the basis it was taken in and the per-time mean height.
void write_spectra(const Group& root, const growth::InterfaceAnalysis& a) {
  const auto& sp = a.spectra;
  const std::size_t M = sp.k_per_m.size(), T = sp.time_s.size();
  Group g = root.group("spectra");
  g.attr("basis", a.spectrum_description);
  g.attr("basis_name", std::string(spectral::to_string(a.basis)));
  g.attr("amplitude", std::string("cosine amplitude 2|Z_m|/N of Eq. (7), mean removed"));
  g.write("k_per_mm",
          scaled(sp.k_per_m, 1e-3),
          "1/mm",
          "wavenumber k = m / L (box) or m / (2 L) (wall modes), cycles per mm");
  g.write("time_s", sp.time_s, "s");
  std::vector<double> amp;
  amp.reserve(M * T);
  for (const auto& row : sp.amplitude_m) {
    for (double v : row) amp.push_back(units::m_to_mm(v));
  }
  g.write("amplitude_mm", amp, M, T, "mm", "A(k, t), [mode, time]");
  g.write("mean_height_mm", scaled(a.mean_height_m, 1e3), "mm");
  std::vector<std::int64_t> filled(a.filled_columns.begin(), a.filled_columns.end());
  g.write("filled_columns", filled, "columns without interface, interpolated, per time");
}

// The fit settings of /growth, as attributes (what produced the table).
void write_fit_settings(const Group& g, const growth::AnalysisOptions& options) {
  const auto& o = options.fit;
  g.attr("max_amplitude_per_wavelength", o.max_amplitude_per_wavelength);
  g.attr("onset_factor", o.onset_factor);
  g.attr("min_growth_factor", o.min_growth_factor);
  g.attr("plateau_correction", static_cast<std::int64_t>(o.subtract_plateau));
  g.attr("min_points", static_cast<std::int64_t>(o.min_points));
  g.attr("min_significance", o.min_significance);
  g.attr("min_efolds", o.min_efolds);
  g.attr("error_method", std::string(growth::fit_method_description()));
  g.attr("missing_values", std::string("NaN where status != 'grew'"));
}

// The per-mode table of /growth: one value per mode in each column, NaN where status != 'grew'.
void write_mode_table(const Group& g, const growth::InterfaceAnalysis& a) {
  std::vector<double> k, n, ne, a0, t0, t1, plateau, onset, rms;
  std::vector<double> ne_white, ne_plateau, rho, rho_w, spread, onset_e, efolds, plateau_e;
  std::vector<std::int64_t> pts;
  std::vector<std::string> status, note;
  std::vector<double> plateau_signal;
  for (std::size_t mi = 0; mi < a.growth.modes.size(); ++mi) {
    const auto& f = a.growth.modes[mi];
    const bool grew = f.status == ModeStatus::kGrew;
    plateau_signal.push_back(grew ? units::m_to_mm(f.plateau_signal_m) : kNaN);
    k.push_back(units::per_m_to_per_mm(f.k_per_m));
    n.push_back(grew ? f.n_per_s : kNaN);
    ne.push_back(grew ? f.n_stderr_per_s : kNaN);
    a0.push_back(grew ? units::m_to_mm(f.a0_m) : kNaN);
    t0.push_back(grew ? f.window_start_s : kNaN);
    t1.push_back(grew ? f.window_end_s : kNaN);
    onset.push_back(grew ? f.onset_s : kNaN);
    rms.push_back(grew ? f.rms_log_residual : kNaN);
    ne_white.push_back(grew ? f.n_stderr_white_per_s : kNaN);
    ne_plateau.push_back(grew ? f.n_stderr_plateau_per_s : kNaN);
    rho.push_back(grew ? f.noise_correlation : kNaN);
    rho_w.push_back(grew ? f.noise_correlated_fraction : kNaN);
    spread.push_back(grew ? f.window_spread_per_s : kNaN);
    onset_e.push_back(grew ? f.onset_stderr_s : kNaN);
    efolds.push_back(grew ? f.efolds : kNaN);
    plateau_e.push_back(units::m_to_mm(f.plateau_stderr_m));
    plateau.push_back(units::m_to_mm(f.plateau_m));
    pts.push_back(static_cast<std::int64_t>(f.window_points));
    status.push_back(a.growth.mode_label(mi));
    note.push_back(f.note);
  }
  g.write("k_per_mm", k, "1/mm");
  g.write_strings("status",
                  status,
                  "grew | no growth | too few points | harmonic of k = K 1/mm (h = H) | late "
                  "(growth only at the end of the linear regime) | grew (outside the band); "
                  "k_c is the fastest 'grew'");
  g.write_strings("note", note);
  g.write("growth_rate_per_s", n, "1/s", "n in A = A0 exp(n t)");
  g.write("growth_rate_stderr_per_s", ne, "1/s");
  g.write("a0_mm", a0, "mm");
  g.write("window_start_s", t0, "s");
  g.write("window_end_s", t1, "s");
  g.write("plateau_mm", plateau, "mm", "noise plateau level P");
  g.write("onset_s", onset, "s", "ln(P_s / A0) / n, P_s = plateau_signal_mm");
  g.write("plateau_signal_mm",
          plateau_signal,
          "mm",
          "the interface's own plateau: its coherent part (docs/theory.md, G7), the incoherent "
          "noise removed");
  g.write("rms_log_residual", rms, "1");
  g.write("growth_rate_stderr_white_per_s",
          ne_white,
          "1/s",
          "the s.e. white noise would give (no time correlation), for comparison");
  g.write("growth_rate_stderr_plateau_per_s",
          ne_plateau,
          "1/s",
          "part of the s.e. propagated from the plateau estimate");
  g.write("noise_correlation",
          rho,
          "1",
          "AR(1) correlation rho per frame step of the noise model (corr(lag k) = w rho^k)");
  g.write("noise_correlated_fraction",
          rho_w,
          "1",
          "w: the AR(1) part's share of the noise variance (the rest is white)");
  g.write("window_spread_per_s",
          spread,
          "1/s",
          "max |n' - n| over alternative fit windows (diagnostic)");
  g.write("onset_stderr_s", onset_e, "s");
  g.write("efolds", efolds, "1", "n (t1 - t0) over the fit window");
  g.write("plateau_stderr_mm", plateau_e, "mm");
  g.write("window_points", pts);
}

// What /growth concludes over all modes: k_c, the dominant mode, the end of the linear regime and
// the noise floor.
void write_growth_conclusions(const Group& g, const growth::InterfaceAnalysis& a) {
  std::vector<std::int64_t> dom(a.growth.dominant_index.begin(), a.growth.dominant_index.end());
  g.write("dominant_mode_index", dom, "index into k_per_mm of the largest mode, per time");
  g.attr("kc_index",
         a.growth.kc_index ? static_cast<std::int64_t>(*a.growth.kc_index) : std::int64_t{-1});
  g.attr("dominant_constant", static_cast<std::int64_t>(a.growth.dominant_constant));
  g.attr("dominant_is_kc_fraction", a.growth.dominant_is_kc_fraction);
  g.attr("dominant_in_window_index",
         a.growth.dominant_in_window_index
             ? static_cast<std::int64_t>(*a.growth.dominant_in_window_index)
             : std::int64_t{-1});
  g.attr("dominant_disagrees", static_cast<std::int64_t>(a.growth.dominant_disagrees));
  if (a.growth.linear_end_s) {
    g.attr("linear_end_s", *a.growth.linear_end_s);
    g.attr("linear_end_reason", a.growth.linear_end_reason);
    if (a.growth.nonlinear_mode_index) {
      g.attr("linear_end_mode_k_per_mm",
             units::per_m_to_per_mm(a.growth.modes[*a.growth.nonlinear_mode_index].k_per_m));
    }
  }
  if (a.edge_end_s) g.attr("edge_end_s", *a.edge_end_s);
  g.attr(
      "noise_floor_mm",
      a.growth.noise_floor.known ? units::m_to_mm(std::sqrt(a.growth.noise_floor.power_m2)) : kNaN);
  g.attr("noise_floor_modes", static_cast<std::int64_t>(a.growth.noise_floor.modes));
  g.attr("k_c_rule", std::string(growth::kc_rule_description()));
}

// /growth: the settings, the mode table, then the conclusions.
void write_growth(const Group& root,
                  const growth::InterfaceAnalysis& a,
                  const growth::AnalysisOptions& options) {
  Group g = root.group("growth");
  write_fit_settings(g, options);
  write_mode_table(g, a);
  write_growth_conclusions(g, a);
}

// /theory: the bed's properties, the measured dispersion and, when the theory is available, the
// fits of Eq. (8) and their smooth curves.
void write_theory(const Group& root,
                  const growth::InterfaceAnalysis& a,
                  const growth::AnalysisOptions& options) {
  Group g = root.group("theory");
  const auto& bed = options.bed;
  g.attr("rho_heavy_kg_m3", bed.rho_heavy);
  g.attr("rho_light_kg_m3", bed.rho_light);
  g.attr("phi", bed.phi);
  g.attr("g_m_s2", bed.g);
  g.attr("eta_ratio", options.eta_fit.eta_ratio);
  const auto& th = a.theory;
  g.attr("available", static_cast<std::int64_t>(th.available));
  g.attr("note", th.note.empty() ? th.fitted.note : th.note);
  std::vector<double> mk, mn, me;
  for (const auto& p : a.dispersion) {
    mk.push_back(units::per_m_to_per_mm(p.k_per_m));
    mn.push_back(p.n_per_s);
    me.push_back(p.n_stderr_per_s);
  }
  g.write("measured_k_per_mm", mk, "1/mm");
  g.write("measured_n_per_s", mn, "1/s");
  g.write("measured_n_stderr_per_s", me, "1/s");
  if (!th.available) return;
  g.attr("lambda_c_mm", units::m_to_mm(th.lambda_c_m));
  g.attr("eta_from_lambda_pa_s", th.eta_from_lambda_pa_s);
  g.attr("eta_fit_pa_s", th.fitted.eta_light_pa_s);
  g.attr("eta_fit_chi2_reduced", th.fitted.chi2_reduced);
  g.attr("eta_from_lambda_chi2_reduced", th.at_eta_from_lambda.chi2_reduced);
  g.write("eq8_fit_n_per_s", th.fitted.model_n_per_s, "1/s", "Eq. (8), fitted eta");
  g.write("eq8_fit_residual_per_s", th.fitted.residual_per_s, "1/s", "measured - model");
  g.write("eq8_lambda_n_per_s",
          th.at_eta_from_lambda.model_n_per_s,
          "1/s",
          "Eq. (8), eta from Eq. (12)");
  g.write("eq8_lambda_residual_per_s", th.at_eta_from_lambda.residual_per_s, "1/s");
  g.attr("eta_from_lambda_stderr_pa_s", th.eta_from_lambda_stderr_pa_s);
  g.attr("eta_fit_stderr_pa_s", th.fitted.eta_stderr_pa_s);
  g.attr("eq8_n_at_kc_eta_from_lambda_per_s", th.eq8_n_at_kc_eta_from_lambda_per_s);
  g.attr("eq8_peak_at_kc_eta_pa_s", th.eq8_peak_at_kc_eta_pa_s);
  g.attr("eq8_peak_at_kc_n_max_per_s", th.eq8_peak_at_kc_n_max_per_s);
  g.attr("g_eff_to_match_m_s2", th.g_eff_to_match_m_s2);
  g.attr("puzzle", th.puzzle);
  // Smooth theory curves, computed by the analysis (lib/growth); stored as they are.
  g.write("curve_k_per_mm", scaled(th.curve_k_per_m, 1e-3), "1/mm");
  g.write("curve_eq8_fit_n_per_s", th.curve_eq8_fit_n_per_s, "1/s");
  g.write("curve_eq8_lambda_n_per_s", th.curve_eq8_lambda_n_per_s, "1/s");
  g.write("curve_chandrasekhar_fit_n_per_s", th.curve_chandrasekhar_fit_n_per_s, "1/s");
  g.write("curve_inviscid_n_per_s", th.curve_inviscid_n_per_s, "1/s");
}

}  // namespace

void write_analysis(const Group& root,
                    const growth::InterfaceAnalysis& a,
                    const growth::AnalysisOptions& options) {
  write_spectra(root, a);
  write_growth(root, a, options);
  write_theory(root, a, options);
}

nlohmann::json analysis_summary(const growth::InterfaceAnalysis& a,
                                const growth::AnalysisOptions& options) {
  nlohmann::json j;
  const auto* kc = a.growth.kc();
  j["frames"] = a.spectra.time_s.size();
  j["spectrum_basis"] = a.spectrum_description;
  j["k_c_per_mm"] = number_or_null(kc, kc ? units::per_m_to_per_mm(kc->k_per_m) : 0);
  j["lambda_c_mm"] = number_or_null(kc, kc ? 1e3 / kc->k_per_m : 0);
  j["growth_rate_per_s"] = number_or_null(kc, kc ? kc->n_per_s : 0);
  j["growth_rate_stderr_per_s"] = number_or_null(kc, kc ? kc->n_stderr_per_s : 0);
  j["fit_window_s"] =
      kc ? nlohmann::json::array({kc->window_start_s, kc->window_end_s}) : nlohmann::json(nullptr);
  j["onset_s"] = number_or_null(kc, kc ? kc->onset_s : 0);
  j["onset_stderr_s"] = number_or_null(kc, kc ? kc->onset_stderr_s : 0);
  // Empty, or why the onset is only an upper bound (the plateau's coherent part is not resolved).
  j["onset_note"] = kc ? kc->onset_note : std::string();
  j["fit_points"] = kc ? nlohmann::json(kc->window_points) : nlohmann::json(nullptr);
  j["efolds"] = number_or_null(kc, kc ? kc->efolds : 0);
  j["noise_correlation"] = number_or_null(kc, kc ? kc->noise_correlation : 0);
  j["noise_correlated_fraction"] = number_or_null(kc, kc ? kc->noise_correlated_fraction : 0);
  j["plateau_mm"] = number_or_null(kc, kc ? units::m_to_mm(kc->plateau_m) : 0);
  j["plateau_signal_mm"] = number_or_null(kc, kc ? units::m_to_mm(kc->plateau_signal_m) : 0);
  j["frozen_floor_mm"] = number_or_null(kc, kc ? units::m_to_mm(kc->frozen_floor_m) : 0);
  j["noise_floor_mm"] =
      number_or_null(a.growth.noise_floor.known,
                     units::m_to_mm(std::sqrt(std::max(0.0, a.growth.noise_floor.power_m2))));
  j["k_c_rule"] = growth::kc_rule_description();
  j["error_method"] = growth::fit_method_description();
  j["spectrum_basis_name"] = spectral::to_string(a.basis);
  j["dominant_mode_constant"] = a.growth.dominant_constant;
  j["dominant_disagrees"] = a.growth.dominant_disagrees;
  j["dominant_k_per_mm"] = a.growth.dominant_in_window_index
                               ? nlohmann::json(units::per_m_to_per_mm(
                                     a.growth.modes[*a.growth.dominant_in_window_index].k_per_m))
                               : nlohmann::json(nullptr);
  j["linear_regime_end_s"] =
      a.growth.linear_end_s ? nlohmann::json(*a.growth.linear_end_s) : nlohmann::json(nullptr);
  j["linear_regime_end_reason"] =
      a.growth.linear_end_s ? nlohmann::json(a.growth.linear_end_reason) : nlohmann::json(nullptr);
  j["dominant_is_kc_fraction"] = a.growth.dominant_is_kc_fraction;
  nlohmann::json neighbours = nlohmann::json::array();
  for (std::size_t i : a.growth.kc_neighbours()) {
    const auto& f = a.growth.modes[i];
    const bool grew = f.status == ModeStatus::kGrew;
    neighbours.push_back({{"k_per_mm", units::per_m_to_per_mm(f.k_per_m)},
                          {"status", a.growth.mode_label(i)},
                          {"growth_rate_per_s", number_or_null(grew, f.n_per_s)},
                          {"growth_rate_stderr_per_s", number_or_null(grew, f.n_stderr_per_s)}});
  }
  j["k_c_neighbours"] = neighbours;
  nlohmann::json modes = nlohmann::json::array(), excluded = nlohmann::json::array();
  for (std::size_t i = 0; i < a.growth.modes.size(); ++i) {
    const auto& f = a.growth.modes[i];
    if (f.status != ModeStatus::kGrew) continue;
    if (!a.growth.independent(i)) {
      excluded.push_back({{"k_per_mm", units::per_m_to_per_mm(f.k_per_m)},
                          {"status", a.growth.mode_label(i)},
                          {"growth_rate_per_s", f.n_per_s},
                          {"growth_rate_stderr_per_s", f.n_stderr_per_s},
                          {"fit_window_s", {f.window_start_s, f.window_end_s}}});
      continue;
    }
    modes.push_back({{"k_per_mm", units::per_m_to_per_mm(f.k_per_m)},
                     {"growth_rate_per_s", f.n_per_s},
                     {"growth_rate_stderr_per_s", f.n_stderr_per_s},
                     {"onset_s", f.onset_s},
                     {"onset_stderr_s", f.onset_stderr_s},
                     {"fit_window_s", {f.window_start_s, f.window_end_s}}});
  }
  j["modes"] = modes;
  j["excluded_modes"] = excluded;
  const auto& th = a.theory;
  j["eta_from_lambda_pa_s"] = number_or_null(th.available, th.eta_from_lambda_pa_s);
  j["eta_from_lambda_stderr_pa_s"] = number_or_null(th.available, th.eta_from_lambda_stderr_pa_s);
  j["eta_from_dispersion_fit_pa_s"] =
      number_or_null(th.available && th.fitted.ok, th.fitted.eta_light_pa_s);
  j["eta_from_dispersion_fit_stderr_pa_s"] =
      number_or_null(th.available && th.fitted.ok, th.fitted.eta_stderr_pa_s);
  j["eta_ratio"] = options.eta_fit.eta_ratio;
  j["eta_fit_chi2_reduced"] = number_or_null(th.available && th.fitted.ok, th.fitted.chi2_reduced);
  j["eta_from_lambda_chi2_reduced"] =
      number_or_null(th.available, th.at_eta_from_lambda.chi2_reduced);
  if (th.available && kc) {
    j["eq8_n_at_k_c_with_eta_from_lambda_per_s"] = th.eq8_n_at_kc_eta_from_lambda_per_s;
    j["eq8_n_max_with_peak_at_k_c_per_s"] = th.eq8_peak_at_kc_n_max_per_s;
    j["eq8_eta_with_peak_at_k_c_pa_s"] = th.eq8_peak_at_kc_eta_pa_s;
    j["g_eff_to_match_measured_m_s2"] = th.g_eff_to_match_m_s2;
  }
  std::string note = th.available ? th.puzzle : th.note;
  if (th.available && !th.fitted.note.empty()) note += "; " + th.fitted.note;
  if (kc) note += std::string("; k_c rule: ") + growth::kc_rule_description();
  if (a.growth.dominant_disagrees) {
    note += "; the largest-amplitude mode over k_c's window is not k_c (dominant_k_per_mm)";
  }
  j["note"] = note;
  return j;
}

}  // namespace fingering::results
