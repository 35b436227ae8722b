#pragma once
// results.h5 and summary.json of `fingering simulate fluidisation` (kind "fluidisation"): the
// provenance, then /fluidisation with the curve (one row per inlet velocity) and the bed's
// numbers as attributes (docs/formats.md). The report draws it (Fig. "fluidisation").
#include <nlohmann/json.hpp>

#include "fingering/coupling/fluidisation_curve.hpp"
#include "fingering/results/analysis_io.hpp"
#include "fingering/results/outputs.hpp"

namespace fingering::results {

/// The summary keys: particles, diameter_mm, density_kg_m3, weight_per_area_pa, the void
/// fractions, the four U_mf (null where not found) and the points.
nlohmann::json fluidisation_summary(const coupling::FluidisationCurve& c);

void write_fluidisation(const OutputPaths& paths,
                        const Provenance& provenance,
                        const coupling::FluidisationCurve& curve);

}  // namespace fingering::results
