#pragma once
// Flags shared by the front ends that end in the one analysis (images, dumps): spectrum basis,
// fit window rules, and the bed properties for the theory comparison; plus writing results.h5
// and summary.json the same way for both.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fingering/core/checks.hpp"
#include "fingering/core/progress.hpp"
#include "fingering/growth/interface_analysis.hpp"
#include "fingering/imaging/interface.hpp"
#include "fingering/results/analysis_io.hpp"

namespace fingering::app {

/// --basis: the spectrum basis, or auto (wall unless x is periodic: growth decides per input).
enum class BasisFlag { kAuto, kWall, kBox, kFft };

struct AnalysisFlags {
  BasisFlag basis = BasisFlag::kAuto;
  spectral::Window window = spectral::Window::kNone;  // kHann with --basis fft only
  int max_mode = 0;
  double max_k_per_mm = 0;
  std::string fit_window;  // "T0:T1" in s, empty = automatic
  double onset_factor = 2.0;
  double min_growth_factor = 3.0;
  double max_amplitude_per_lambda = 0.4;
  bool no_plateau_correction = false;
  double rho_heavy = 6000, rho_light = 2500, phi = 0.6, g = 9.81, eta_ratio = 1.0;
};

void add_analysis_flags(CLI::App& cmd, AnalysisFlags& f);

/// --rule: the interface rule, the one selector of both front ends (images: each thresholded
/// frame; dumps: the rendered slab). A new rule is an enumerator in imaging/interface.hpp, its
/// code in interface.cpp and its word in this flag's table.
CLI::Option* add_rule_flag(CLI::App& cmd, imaging::InterfaceRule& rule, const std::string& where);
/// The flag's word for `rule`, for the provenance.
std::string rule_name(imaging::InterfaceRule rule);
/// Validates and converts (InputError naming the flag).
growth::AnalysisOptions analysis_options(const AnalysisFlags& f);
nlohmann::json to_json(const AnalysisFlags& f);

struct OutputFlags {
  std::filesystem::path out;      // results.h5
  std::filesystem::path summary;  // summary.json
  bool force = false;
  bool quiet = false;
  ProgressMode progress = ProgressMode::kAuto;  // --progress
};

void add_output_flags(CLI::App& cmd, OutputFlags& f);
/// Before any work: refuses to overwrite existing outputs without --force, and refuses outputs
/// that coincide with each other (`more`: e.g. --csv-dir) or with an input, or cannot be created.
void check_outputs(const OutputFlags& f,
                   const std::vector<std::filesystem::path>& inputs,
                   const std::vector<OutputPath>& more = {});

/// Threads for a --threads flag: the value, or for 0 OpenMP's default (OMP_NUM_THREADS, else
/// every core this process may use; core/parallel.hpp).
unsigned resolve_threads(unsigned flag);

/// A short human-readable account of the analysis on stdout (unless quiet).
void print_analysis(const growth::InterfaceAnalysis& a, const OutputFlags& f);
/// The account's last line, every file the command wrote: "wrote  out.h5, summary.json, csv/"
/// (results.h5, summary.json when given, then `more`; a folder ends in '/'), unless quiet.
void print_written(const OutputFlags& f, const std::vector<std::filesystem::path>& more_dirs = {});

}  // namespace fingering::app
