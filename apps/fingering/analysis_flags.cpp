#include "analysis_flags.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "choice_flags.hpp"
#include "fingering/core/atomic_file.hpp"
#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/parallel.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/core/units.hpp"

namespace fingering::app {
namespace {

// One table per choice flag (choice_flags.hpp): CLI11 turns the text into the enum, to_json()
// turns it back.
const Choices<BasisFlag> kBasisNames{{"auto", BasisFlag::kAuto},
                                     {"wall", BasisFlag::kWall},
                                     {"box", BasisFlag::kBox},
                                     {"fft", BasisFlag::kFft}};
const Choices<spectral::Window> kWindowNames{{"none", spectral::Window::kNone},
                                             {"hann", spectral::Window::kHann}};
const Choices<imaging::InterfaceRule> kRuleNames{{"attached", imaging::InterfaceRule::kAttached},
                                                 {"column", imaging::InterfaceRule::kColumn}};

}  // namespace

void add_analysis_flags(CLI::App& cmd, AnalysisFlags& f) {
  add_choice(cmd,
             "--basis",
             f.basis,
             kBasisNames,
             "spectrum basis: auto (wall unless x is periodic), wall (side-wall cosine modes "
             "k = m/(2 L_box)), box (periodic modes k = m/L_box), both by least squares on "
             "the analysed columns, or fft (plain FFT of the analysed window)");
  add_choice(cmd, "--window", f.window, kWindowNames, "window for --basis fft: none or hann");
  cmd.add_option("--max-mode", f.max_mode, "highest mode number analysed (0 = automatic)");
  cmd.add_option(
      "--max-k-per-mm", f.max_k_per_mm, "fit and report only modes with k <= this, 1/mm (0 = all)");
  cmd.add_option("--fit-window",
                 f.fit_window,
                 "T0:T1 in s: fit every mode on this window instead of choosing it automatically");
  cmd.add_option("--onset-factor",
                 f.onset_factor,
                 "the automatic fit window starts once A stays above this times the plateau")
      ->capture_default_str();
  cmd.add_option("--min-growth-factor",
                 f.min_growth_factor,
                 "a mode grew if max A exceeds this times its plateau")
      ->capture_default_str();
  cmd.add_option("--max-amplitude-per-lambda",
                 f.max_amplitude_per_lambda,
                 "fit only while A < this times the wavelength (paper: 0.4)")
      ->capture_default_str();
  cmd.add_flag("--no-plateau-correction",
               f.no_plateau_correction,
               "fit A itself (the paper's plain fit) instead of sqrt(A^2 - plateau^2)");
  cmd.add_option("--rho-heavy", f.rho_heavy, "heavy particle density, kg/m^3")
      ->capture_default_str();
  cmd.add_option("--rho-light", f.rho_light, "light particle density, kg/m^3")
      ->capture_default_str();
  cmd.add_option("--phi", f.phi, "bulk solid fraction")->capture_default_str();
  cmd.add_option("--g", f.g, "gravitational acceleration, m/s^2")->capture_default_str();
  cmd.add_option("--eta-ratio", f.eta_ratio, "eta_heavy / eta_light held fixed in the fits")
      ->capture_default_str();
}

CLI::Option* add_rule_flag(CLI::App& cmd, imaging::InterfaceRule& rule, const std::string& where) {
  return add_choice(cmd,
                    "--rule",
                    rule,
                    kRuleNames,
                    "interface rule" + where +
                        ": attached (boundary of the heavy region attached to the top; ignores "
                        "specks) or column (the paper's first heavy->light change)");
}

std::string rule_name(imaging::InterfaceRule rule) { return name_of(kRuleNames, rule); }

growth::AnalysisOptions analysis_options(const AnalysisFlags& f) {
  // Bounds with their reasons (docs/reliability.md).
  require_count_in_range(f.max_mode, 0, 10000, "--max-mode", "0 = automatic");
  require_in_range(f.max_k_per_mm, 0, 1e3, "--max-k-per-mm", "0 = all modes", "1/mm");
  require_in_range(f.onset_factor, Range::above(0, 1e3), "--onset-factor", "times the plateau");
  require_in_range(
      f.min_growth_factor, Range::above(0, 1e6), "--min-growth-factor", "times the plateau");
  require_in_range(f.max_amplitude_per_lambda,
                   Range::above(0, 10),
                   "--max-amplitude-per-lambda",
                   "the paper uses 0.4");
  require_in_range(
      f.rho_heavy, Range::above(0, 1e5), "--rho-heavy", "a particle density", "kg/m^3");
  require_in_range(
      f.rho_light, Range::above(0, 1e5), "--rho-light", "a particle density", "kg/m^3");
  require_in_range(f.phi, Range::above(0, 1), "--phi", "a solid fraction");
  require_in_range(f.g, Range::above(0, 1e4), "--g", "a gravitational acceleration", "m/s^2");
  require_in_range(f.eta_ratio, 1e-6, 1e6, "--eta-ratio", "a viscosity ratio");
  growth::AnalysisOptions o;
  o.auto_basis = f.basis == BasisFlag::kAuto;
  o.spectrum.basis = f.basis == BasisFlag::kFft   ? spectral::Basis::kWindowFft
                     : f.basis == BasisFlag::kBox ? spectral::Basis::kBoxModes
                                                  : spectral::Basis::kWallModes;
  o.spectrum.window = f.window;
  if (f.window == spectral::Window::kHann && f.basis != BasisFlag::kFft) {
    throw InputError("--window hann: only with --basis fft (the mode bases need no window)");
  }
  o.spectrum.max_mode = f.max_mode;
  o.spectrum.max_mode_name = "--max-mode";
  o.max_k_per_m = units::per_mm_to_per_m(f.max_k_per_mm);
  if (!f.fit_window.empty()) {
    const auto colon = f.fit_window.find(':');
    if (colon == std::string::npos) {
      throw InputError("--fit-window: expected T0:T1 in s, got '" + f.fit_window + "'");
    }
    const double t0 = parse_double(f.fit_window.substr(0, colon), "--fit-window");
    const double t1 = parse_double(f.fit_window.substr(colon + 1), "--fit-window");
    if (!(t1 > t0)) throw InputError("--fit-window: expected T0 < T1, got '" + f.fit_window + "'");
    o.fit.window_start_s = t0;
    o.fit.window_end_s = t1;
  }
  o.fit.onset_factor = f.onset_factor;
  o.fit.min_growth_factor = f.min_growth_factor;
  o.fit.max_amplitude_per_wavelength = f.max_amplitude_per_lambda;
  o.fit.subtract_plateau = !f.no_plateau_correction;
  o.eta_fit.eta_ratio = f.eta_ratio;
  o.bed.rho_heavy = f.rho_heavy;
  o.bed.rho_light = f.rho_light;
  o.bed.phi = f.phi;
  o.bed.g = f.g;
  // Flag names in the message: the theory library names quantities, the user typed flags.
  try {
    o.bed.validate_densities();
  } catch (const InputError& e) {
    throw InputError(std::string("--rho-heavy/--rho-light/--phi/--g: ") + e.what());
  }
  return o;
}

nlohmann::json to_json(const AnalysisFlags& f) {
  return {{"basis", name_of(kBasisNames, f.basis)},
          {"window", name_of(kWindowNames, f.window)},
          {"max_mode", f.max_mode},
          {"max_k_per_mm", f.max_k_per_mm},
          {"fit_window", f.fit_window},
          {"onset_factor", f.onset_factor},
          {"min_growth_factor", f.min_growth_factor},
          {"max_amplitude_per_lambda", f.max_amplitude_per_lambda},
          {"plateau_correction", !f.no_plateau_correction},
          {"rho_heavy_kg_m3", f.rho_heavy},
          {"rho_light_kg_m3", f.rho_light},
          {"phi", f.phi},
          {"g_m_s2", f.g},
          {"eta_ratio", f.eta_ratio}};
}

void add_output_flags(CLI::App& cmd, OutputFlags& f) {
  cmd.add_option("--out", f.out, "results file (HDF5) to write")->required();
  cmd.add_option("--summary", f.summary, "summary JSON file to write");
  cmd.add_flag("--force", f.force, "overwrite existing output files");
  cmd.add_flag("--quiet", f.quiet, "no progress bar and no report on stdout");
  add_progress_flag(cmd, f.progress);
}

void check_outputs(const OutputFlags& f,
                   const std::vector<std::filesystem::path>& inputs,
                   const std::vector<OutputPath>& more) {
  check_can_write(f.out, f.force, "--out", "--force");
  if (!f.summary.empty()) check_can_write(f.summary, f.force, "--summary", "--force");
  std::vector<OutputPath> outputs = {{"--out", f.out, false}};
  if (!f.summary.empty()) outputs.push_back({"--summary", f.summary, false});
  outputs.insert(outputs.end(), more.begin(), more.end());
  check_distinct_outputs(outputs, inputs);
}

unsigned resolve_threads(unsigned flag) { return flag > 0 ? flag : default_threads(); }

void print_written(const OutputFlags& f, const std::vector<std::filesystem::path>& more_dirs) {
  if (f.quiet) return;
  std::string list = f.out.string();
  if (!f.summary.empty()) list += ", " + f.summary.string();
  for (const auto& d : more_dirs) {
    std::string name = d.string();
    if (!name.empty() && name.back() != '/') name += '/';
    list += ", " + name;
  }
  std::printf("wrote                  %s\n", list.c_str());
}

void print_analysis(const growth::InterfaceAnalysis& a, const OutputFlags& f) {
  if (f.quiet) return;
  std::printf("frames analysed        %zu\n", a.spectra.time_s.size());
  std::printf("spectrum               %s\n", a.spectrum_description.c_str());
  const auto* kc = a.growth.kc();
  if (!kc) {
    std::printf("result                 %s\n", a.theory.note.c_str());
    return;
  }
  std::printf("k_c                    %.5g 1/mm (lambda_c %.4g mm)\n",
              units::per_m_to_per_mm(kc->k_per_m),
              1e3 / kc->k_per_m);
  std::printf("n(k_c)                 %.4g +- %.2g 1/s on [%.3g, %.3g] s (%zu samples)\n",
              kc->n_per_s,
              kc->n_stderr_per_s,
              kc->window_start_s,
              kc->window_end_s,
              kc->window_points);
  std::printf("onset                  %.4g +- %.2g s%s%s\n",
              kc->onset_s,
              kc->onset_stderr_s,
              kc->onset_note.empty() ? "" : "  note: ",
              kc->onset_note.c_str());
  std::printf("k_c is largest         in %.0f%% of its fit window\n",
              100 * a.growth.dominant_is_kc_fraction);
  std::printf("modes that grew        %zu\n", a.dispersion.size());
  for (const auto& p : a.dispersion) {
    std::printf("  k %.5g 1/mm  n %.4g +- %.2g 1/s\n",
                units::per_m_to_per_mm(p.k_per_m),
                p.n_per_s,
                p.n_stderr_per_s);
  }
  for (std::size_t i = 0; i < a.growth.modes.size(); ++i) {
    const auto& mf = a.growth.modes[i];
    if (mf.status != growth::ModeStatus::kGrew || a.growth.independent(i)) continue;
    std::printf("  not k_c: k %.5g 1/mm  n %.4g +- %.2g 1/s  %s\n",
                units::per_m_to_per_mm(mf.k_per_m),
                mf.n_per_s,
                mf.n_stderr_per_s,
                a.growth.mode_label(i).c_str());
  }
  if (a.growth.dominant_disagrees) {
    std::printf("warning                the largest-amplitude mode is k = %.5g 1/mm, not k_c\n",
                units::per_m_to_per_mm(a.growth.modes[*a.growth.dominant_in_window_index].k_per_m));
  }
  std::printf("eta from lambda_c      %.4g +- %.2g Pa s (Eq. 12; Eq. 8 chi2/dof %.3g)\n",
              a.theory.eta_from_lambda_pa_s,
              a.theory.eta_from_lambda_stderr_pa_s,
              a.theory.at_eta_from_lambda.chi2_reduced);
  if (a.theory.fitted.ok) {
    std::printf("eta fitted to n(k)     %.4g +- %.2g Pa s (Eq. 8; chi2/dof %.3g)%s%s\n",
                a.theory.fitted.eta_light_pa_s,
                a.theory.fitted.eta_stderr_pa_s,
                a.theory.fitted.chi2_reduced,
                a.theory.fitted.note.empty() ? "" : "  note: ",
                a.theory.fitted.note.c_str());
  }
  if (!a.theory.puzzle.empty()) std::printf("puzzle                 %s\n", a.theory.puzzle.c_str());
}

}  // namespace fingering::app
