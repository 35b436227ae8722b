#pragma once
// Private to lib/imaging: the pieces of the synthetic interface model that rendering
// (synth_render.cpp) shares with the model and its ground truth (synth.cpp).
#include <vector>

#include "fingering/imaging/synth.hpp"

namespace fingering::imaging::detail {

/// Vertical extent of the cap at x (false when x is outside it).
bool cap_span(const SynthCap& cap, double x_m, double& bottom_m, double& top_m);

/// Interface height at x and time t with the fluctuation amplitudes xi (fluctuation_m).
double z_with(const SynthOptions& o, double x_m, double t_s, const std::vector<double>& xi);

/// The overhanging cap at time t with the fluctuation xi (absent unless o.overhang).
SynthCap cap_with(const SynthOptions& o, double t_s, const std::vector<double>& xi);

}  // namespace fingering::imaging::detail
