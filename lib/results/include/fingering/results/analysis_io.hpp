#pragma once
// The results.h5 layout shared by `fingering images` and `fingering dumps` (docs/formats.md),
// and the summary.json they print. Lengths in mm, wavenumbers in mm^-1 (cycles per mm), times in
// s, rates in 1/s, viscosities in Pa s at this edge; every dataset carries a "units" attribute.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fingering/core/interface_history.hpp"
#include "fingering/growth/interface_analysis.hpp"
#include "fingering/results/h5.hpp"

namespace fingering::results {

inline constexpr int kFormatVersion = 1;

struct Provenance {
  std::string kind;                       ///< "images", "dumps" or "fluidisation"
  std::vector<std::string> command_line;  ///< argv
  std::vector<std::string> inputs;        ///< every input file, in analysis order
  nlohmann::json parameters;              ///< effective options, stored as JSON text
  /// The source the executable was built from (git commit, "-dirty" with uncommitted changes,
  /// "unknown" outside a git checkout); the caller knows it, the library does not.
  std::string source_commit = "unknown";
  std::string created_utc;  ///< ISO 8601 UTC; empty: now (stamped_provenance)
};

/// p with created_utc set to now when empty, so results.h5 and summary.json carry one time.
Provenance stamped_provenance(const Provenance& p);
/// Root attributes (format, version, toolkit version, kind, command line, UTC time, source
/// commit), /inputs and /parameters.
void write_provenance(const Group& root, const Provenance& p);
/// summary.json's "provenance" object: the same toolkit_version, command_line, created_utc and
/// source_commit as results.h5's root attributes.
nlohmann::json provenance_json(const Provenance& p);
/// /interface: x_mm, time_s, z_mm (T x N), valid (T x N).
Group write_interface(const Group& root, const InterfaceHistory& h);
/// /spectra, /growth and /theory from the shared analysis. Only stores: every number, including
/// the theory curves, is computed by the analysis (lib/growth).
void write_analysis(const Group& root,
                    const growth::InterfaceAnalysis& a,
                    const growth::AnalysisOptions& options);

/// The summary keys common to images and dumps: frames, k_c_per_mm, lambda_c_mm,
/// growth_rate_per_s, growth_rate_stderr_per_s, fit_window_s, onset_s, modes,
/// eta_from_lambda_pa_s, eta_from_dispersion_fit_pa_s, and more (null where nothing grew).
nlohmann::json analysis_summary(const growth::InterfaceAnalysis& a,
                                const growth::AnalysisOptions& options);

/// The command line as one shell-quoted string.
std::string join_command_line(const std::vector<std::string>& argv);

}  // namespace fingering::results
