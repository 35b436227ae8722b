#pragma once
// How `fingering theory` prints its results: one JSON object (--json) or a short table. The
// numbers come from lib/theory (summaries.hpp); this file only formats them, in the units users
// type (mm, mm^-1).
#include <vector>

#include "fingering/theory/bed.hpp"
#include "fingering/theory/summaries.hpp"

namespace fingering::app {

/// lambda_mm: the wavelength as given (printed as typed, not round-tripped through m).
void print_viscosity(const theory::ViscosityEstimate& e,
                     double lambda_mm,
                     const theory::Bed& bed,
                     bool json);
/// k_per_mm: the wavenumbers as given (cycles per mm), one per point of `c`.
void print_dispersion(const theory::DispersionCurve& c,
                      const std::vector<double>& k_per_mm,
                      const theory::Bed& bed,
                      bool json);
void print_yield(const theory::YieldEstimate& e,
                 double lambda_mm,
                 const theory::Bed& bed,
                 bool json);
void print_correlation(
    double shear_rate, double phi, const theory::ViscosityCorrelation& c, double eta, bool json);

}  // namespace fingering::app
