#pragma once
// results.h5 and summary.json of `fingering dumps`: the shared layout plus /fields (coarse-
// grained profiles and x-z maps per snapshot, optional time averages), /yield (P at the
// interface, tau_y, Y(t), the onset test) and /render (a few rendered snapshots for figures).
// docs/formats.md.
#include "fingering/dumps/dumps.hpp"
#include "fingering/results/outputs.hpp"

namespace fingering::results {

void write_dumps(const OutputPaths& paths,
                 const Provenance& provenance,
                 const dumps::Analysis& analysis,
                 const dumps::Options& options);

/// The summary keys of a dumps run beyond the shared ones.
nlohmann::json dumps_summary(const dumps::Analysis& analysis, const dumps::Options& options);

}  // namespace fingering::results
