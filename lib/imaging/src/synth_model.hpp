#pragma once
// Private to lib/imaging: the pieces of the synthetic interface model that rendering
// (synth_render.cpp) shares with the model and its ground truth (synth.cpp).
#include <vector>

#include "fingering/imaging/synth.hpp"

namespace fingering::imaging::detail {

/// One cosine of the interface's displacement from z0: amplitude_m cos(k_rad_per_m x + phase_rad),
/// x from the left wall. A box mode has k = 2 pi m / L and its phase; a wall mode k = pi m / L,
/// phase 0 and the sign of cos(phase) in the amplitude; fluctuation j k = pi j / L.
struct DisplacementTerm {
  double amplitude_m = 0.0;
  double k_rad_per_m = 0.0;
  double phase_rad = 0.0;
};

/// The interface's terms at time t with the fluctuation amplitudes xi: z(x, t) = z0 + their sum.
std::vector<DisplacementTerm> displacement_terms(const SynthOptions& o,
                                                 double t_s,
                                                 const std::vector<double>& xi);

/// The largest strain of the grain texture the advection allows: the bound on |dD/dz| and
/// |dD/dx| of the grains' displacement D (advection_share).
inline constexpr double kMaxTextureStrain = 0.3;

/// g, the share of the interface's displacement the grains follow: 1 while the texture's strain
/// bound sum |amplitude| k is at most kMaxTextureStrain (the plateau and the early growth), else
/// that bound over the sum. With g = 1 the column map z -> z + D(x, z) is monotone and carries a
/// grain above z0 above the interface: it keeps its phase. Beyond, the grains follow g of it and
/// the rest passes through them (the bed re-packs), so the texture is never stretched open.
double advection_share(const std::vector<DisplacementTerm>& terms);

/// Vertical extent of the cap at x (false when x is outside it).
bool cap_span(const SynthCap& cap, double x_m, double& bottom_m, double& top_m);

/// Interface height at x and time t with the fluctuation amplitudes xi (fluctuation_m).
double z_with(const SynthOptions& o, double x_m, double t_s, const std::vector<double>& xi);

/// The overhanging cap at time t with the fluctuation xi (absent unless o.overhang).
SynthCap cap_with(const SynthOptions& o, double t_s, const std::vector<double>& xi);

}  // namespace fingering::imaging::detail
