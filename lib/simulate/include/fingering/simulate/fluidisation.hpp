#pragma once
// A fluidisation curve: a settled bed of ONE species in a column, the inlet velocity stepped up,
// the bed's pressure drop measured at each step (docs/gas.md, "Minimum fluidisation"). The
// curve rises along the fixed-bed branch and levels at the bed's buoyant weight per area once
// the bed floats; where the fixed-bed branch dp = a U + b U^2 meets the weight is the U_mf of
// the coupled model, reported beside the drag law's (Koch-Hill, at the bed's void fraction on
// the gas grid and at 0.4) and the Wen-Yu correlation.
//
// The bed is the config's light species (heavy.layer_height_m must be 0; single_species() puts
// the heavy species there), poured and settled by prepare_poured(), with the gas on.
#include <string>
#include <vector>

#include "fingering/coupling/fluidisation_curve.hpp"
#include "fingering/simulate/config.hpp"

namespace fingering::simulate {

enum class Species { kLight, kHeavy };

/// The column of the fluidisation test: 15 mm periodic in x, frictionless front/back walls
/// 10 mm apart (so they carry none of the bed: no Janssen support), 80 mm high, 10 mm of the
/// light species, no vibration, gas on with 2.5 mm cells (5 mm would leave the bed two cells
/// deep, its void fraction smeared and its drag too small; docs/gas.md).
Config fluidisation_column();
/// `c` with the bed made of `s` only: the heavy species' grains (size, spread, density) moved
/// into the light slot for kHeavy, the heavy layer emptied (InputError when `c` sets
/// heavy.layer_height_m to a height: the bed's is light.layer_height_m).
Config single_species(Config c, Species s);

struct FluidisationOptions {
  std::vector<double> velocities_m_per_s = {0.3, 0.6, 1.3, 1.6};  ///< increasing, > 0
  /// A point at U at most the Koch-Hill U_mf at void fraction 0.4 counts as fixed bed: held
  /// fixed_hold_s, averaged over its second half. Above, the bed bubbles: held
  /// fluidised_hold_s, averaged after fluidised_skip_s.
  double fixed_hold_s = 0.03, fluidised_hold_s = 0.12, fluidised_skip_s = 0.02;
  std::string velocities_name = "velocities";  ///< how messages name the velocity list
};

using coupling::FluidisationCurve;
using coupling::FluidisationPoint;

/// The checks of fluidisation_curve before anything is run (a one-species gas bed under
/// gravity, the velocities, and those of a poured run: checked_poured_dt); returns the time step.
double checked_fluidisation_dt(const Config& c, const FluidisationOptions& o);

/// Pours and settles the bed, then steps U through the options' velocities. InputError (one
/// line naming the key or the velocity list) for a config that is not a one-species gas bed.
FluidisationCurve fluidisation_curve(const Config& c,
                                     const FluidisationOptions& o,
                                     bool quiet = true);

}  // namespace fingering::simulate
