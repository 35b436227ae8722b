#pragma once
// The mode classes of a growth analysis (growth_analysis.cpp's steps, private to lib/growth):
// the k_c rules that label a grown mode a harmonic, late or outside the band, the noise floor
// of the non-grown modes, and the frozen detection error of Eq. G8 (docs/theory.md).
#include <cstddef>

#include "fingering/growth/growth_analysis.hpp"
#include "fingering/growth/mode_fit_steps.hpp"

namespace fingering::growth::detail {

/// The k_c rules (docs/theory.md, "Which modes grew, k_c and the linear regime"), in order:
/// harmonics, then late growth, then the band; fills out.roles.
void classify_modes(const AmplitudeHistory& h,
                    std::size_t end_index,
                    const KcRules& rules,
                    GrowthAnalysis& out);
/// The detection error frozen in time at mode m over a plateau of b samples (Eq. G8).
steps::FrozenFloor frozen_floor(const AmplitudeHistory& h,
                                const GrowthAnalysis& g,
                                std::size_t m,
                                std::size_t b,
                                const NoiseCorrelation& noise,
                                const KcRules& rules);
/// The measurement noise floor from the modes that did not grow.
NoiseFloor noise_floor(const AmplitudeHistory& h,
                       std::size_t end_index,
                       const GrowthAnalysis& g,
                       const KcRules& rules);

}  // namespace fingering::growth::detail
