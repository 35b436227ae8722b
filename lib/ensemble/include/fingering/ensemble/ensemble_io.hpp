#pragma once
// Replicates from results files (results.h5 of `fingering images` or `fingering dumps`,
// docs/formats.md) and the ensemble JSON (docs/formats.md, "ensemble.json").
#include <filesystem>
#include <string>
#include <vector>

#include "fingering/ensemble/ensemble.hpp"

namespace fingering::ensemble {

/// The headline numbers of one results file: /growth's k_c mode (attribute kc_index, -1: none),
/// its rate, s.e. and onset, and the spacing of k_per_mm at k_c. InputError naming the file for
/// anything that is not an images or dumps results file.
Replicate read_replicate(const std::filesystem::path& results_h5);

/// The ensemble JSON text: the combined numbers in mm / s units and every replicate's.
std::string ensemble_json(const Ensemble& e,
                          const std::vector<Replicate>& replicates,
                          const std::vector<std::string>& command_line);

}  // namespace fingering::ensemble
