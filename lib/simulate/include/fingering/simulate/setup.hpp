#pragma once
// What a config makes of the engine (lib/dem): the layers to pour, the engine's
// parameters, and the checks of a run before anything is made (the bed against the memory limit,
// the time step against the stability limit). The one place that reads the config's container,
// contact and species keys for the engine.
#include <cstdint>
#include <string>

#include "fingering/dem/engine.hpp"
#include "fingering/dem/insertion.hpp"
#include "fingering/simulate/config.hpp"

namespace fingering::simulate {

/// The layer a species of the config pours (its diameter, spread, density, layer height, and
/// the config's packing fraction).
dem::LayerSpec layer_spec(const Config& c, const SpeciesConfig& s, std::uint8_t species);
/// Engine parameters for a config and time step (the vibrating container).
dem::EngineParams engine_params(const Config& c, double dt);
/// The settling phases' engine parameters: the container at rest.
dem::EngineParams settling_params(const Config& c, double dt);

/// Steps per interval (at least 1).
std::int64_t steps_per(double interval_s, double dt, const std::string& name);

/// Every step count the run derives from a ratio of times (duration, settling, the log,
/// snapshot, checkpoint and coupling intervals), computed once so that one that does not fit is
/// refused before the run folder is made.
void check_step_counts(const Config& c, double dt);

/// Largest stable time step the engine accepts without forcing: 0.3 x the Rayleigh time of the
/// smallest particle (LIGGGHTS' check/timestep/gran rule of thumb).
double stable_dt_limit(const Config& c, const dem::ParticleState& s);
/// Largest particle diameter of the run (the state's, else the layers' largest size; s may be
/// null).
double largest_diameter(const Config& c, const dem::ParticleState* s);
/// The run's time step: dt_s, or dt_safety x the Rayleigh time for dt_s = 0. A dt_s above the
/// stability limit is InputError unless `force`; the message names the override `force_name`.
double choose_dt(const Config& c,
                 const dem::ParticleState* s,
                 bool force,
                 const std::string& force_name);
/// The bed to pour must fit in memory (InputError otherwise).
void require_bed_fits(const Config& c);
/// The engine's neighbour cell list for the particles `s` (null: the poured layers) in the
/// config's container: its memory within the budget, and a periodic x at least 3 cells wide
/// (InputError naming the key otherwise; `where`, e.g. the --initial file, first), checked before
/// the run folder is made.
void require_lists_fit(const Config& c, const dem::ParticleState* s, const std::string& where = "");

}  // namespace fingering::simulate
