#pragma once
// Writing a front end's outputs: results.h5 (provenance, /interface, the shared analysis, then
// the front end's own groups) and summary.json (the analysis summary merged with the front
// end's keys), each to a temporary file renamed into place, so a failed run leaves neither
// half-written. The layout is lib/results' alone (docs/formats.md).
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>

#include "fingering/core/interface_history.hpp"
#include "fingering/growth/interface_analysis.hpp"
#include "fingering/results/analysis_io.hpp"
#include "fingering/results/h5.hpp"

namespace fingering::results {

struct OutputPaths {
  std::filesystem::path results;  ///< results.h5
  std::filesystem::path summary;  ///< summary.json; empty = none
};

/// Adds the front end's groups: called with the root and the /interface group.
using ExtraGroups = std::function<void(const Group& root, const Group& interface)>;

void write_results(const OutputPaths& paths,
                   const Provenance& provenance,
                   const InterfaceHistory& history,
                   const growth::InterfaceAnalysis& analysis,
                   const growth::AnalysisOptions& options,
                   const ExtraGroups& extra,
                   const nlohmann::json& summary_extra);

}  // namespace fingering::results
