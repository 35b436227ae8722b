#pragma once
// results.h5 and summary.json of `fingering images`: the shared layout plus, on /interface, the
// calibration actually used (typed attributes px_per_mm, roi_*_px, wall_px, frame_*_px, so
// figures read numbers instead of re-parsing flags) and the per-frame diagnostics (threshold,
// overhangs, frame files). docs/formats.md.
#include <filesystem>
#include <string>

#include "fingering/growth/interface_analysis.hpp"
#include "fingering/imaging/history.hpp"
#include "fingering/results/outputs.hpp"

namespace fingering::results {

void write_images(const OutputPaths& paths,
                  const Provenance& provenance,
                  const imaging::ExtractedHistory& extracted,
                  const growth::InterfaceAnalysis& analysis,
                  const growth::AnalysisOptions& options,
                  const nlohmann::json& summary_extra);

/// CSV exports of z(x, t) (interface_z_mm.csv: a time column, then one column per x in mm) and
/// A(k, t) (spectra_amplitude_mm.csv) into `dir`, created if needed (InputError naming `what`
/// when it cannot be), each file written atomically.
void write_csv_exports(const std::filesystem::path& dir,
                       const InterfaceHistory& history,
                       const growth::InterfaceAnalysis& analysis,
                       const std::string& what);

/// Frames whose interface is multi-valued somewhere.
std::size_t frames_with_overhangs(const imaging::ExtractedHistory& extracted);

}  // namespace fingering::results
