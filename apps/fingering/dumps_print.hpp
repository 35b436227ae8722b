#pragma once
// What `fingering dumps` says: warnings on stderr for suspicious input that is not an error
// (swapped phase types, contacts without a snapshot), and the short account on stdout.
#include <filesystem>
#include <vector>

#include "analysis_flags.hpp"
#include "fingering/dumps/dumps.hpp"

namespace fingering::app {

/// contact_files: the contact files given (named in the unmatched-contacts warning).
void warn_dumps(const dumps::Analysis& a, const std::vector<std::filesystem::path>& contact_files);
void print_dumps(const dumps::Analysis& a, const dumps::Options& o, const OutputFlags& out);

}  // namespace fingering::app
