#pragma once
// The initial state of a run (docs/generator.md): the layers poured from the seed and settled
// with the container at rest, or the particles of an --initial file and the container its box
// gives.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <string>

#include "fingering/core/progress.hpp"
#include "fingering/dem/engine.hpp"
#include "fingering/simulate/checkpoint.hpp"
#include "fingering/simulate/config.hpp"

namespace fingering::simulate {

/// Writes a checkpoint of a settling phase.
using SettleCheckpoint = std::function<void(const dem::Engine&, RunPhase, const std::mt19937_64&)>;

/// Pours and settles the layers, from layer `first` on (0 light, 1 heavy). `e`: null to pour
/// layer `first`, or its engine part-way through settling (a resumed checkpoint), whose step
/// count is the number of settling steps done. `rng`: the pour's generator as it stands after
/// the pours so far. Checkpoints (if `save`) every checkpoint_interval_s of settling, and right
/// after each pour. Returns the engine at t = 0 with the vibrating container, ready to step.
dem::Engine pour_and_settle(const Config& c,
                            double dt,
                            ProgressMode progress,
                            std::mt19937_64& rng,
                            std::uint8_t first,
                            std::unique_ptr<dem::Engine> e,
                            const SettleCheckpoint& save);
/// Settling checkpoints into `path`: the run's header (`base`: config hash, dt) with the phase
/// and the pour's generator.
SettleCheckpoint settling_checkpoints(const std::filesystem::path& path,
                                      const CheckpointInfo& base);

/// The initial state from the seed: light layer poured and settled, heavy layer poured on top
/// and settled (vibration off). Returns the engine at t = 0, ready to step.
dem::Engine prepare_poured(const Config& c, double dt, bool quiet);
/// The checks of a poured run before anything is made (config ranges, the bed and the neighbour
/// cell list against the memory limit, the time step, the gas settings; InputError naming the
/// key) and its time step.
/// `force_name`: how the message names the override of the time-step check.
double checked_poured_dt(const Config& c, bool force, const std::string& force_name = "force");

/// The container of an --initial file: its box where the config did not set the key.
struct InitialBox {
  double x0_m = 0, y0_m = 0, z0_m = 0;
  double width_m = 0, depth_m = 0, height_m = 0;
  bool periodic_x = false;
  /// The box into the config's container keys.
  void apply(Config& c) const;
};

struct InitialState {
  InitialBox box;
  dem::ParticleState particles;
};

/// Bounds on the particles of an --initial file (and on the config's densities): the densest
/// solid (osmium) is 22,600 kg/m^3; a rifle bullet flies at ~1,000 m/s.
inline constexpr double kMaxParticleDensity = 1e5;  // kg/m^3
inline constexpr double kMaxParticleSpeed = 1e3;    // m/s

/// Particles of an --initial file (snapshot `index` of a dump custom or HDF5 file, read through
/// particles::open_snapshots: 0 the first, -1 the last) and the container they sit in.
InitialState read_initial(const std::filesystem::path& path,
                          const Config& c,
                          std::int64_t index = 0);

/// The checks of an --initial state that need the engine, before anything is written: the cell
/// list within the memory budget (setup.hpp require_lists_fit), then the engine primed with the
/// particles and no overlap of two particles, or of a particle and a wall, above
/// insertion.max_overlap_fraction (InputError naming `file`, the particles' ids or the wall, and
/// by how much). Returns that engine, ready to step.
std::unique_ptr<dem::Engine> checked_initial_engine(const Config& c,
                                                    dem::ParticleState particles,
                                                    double dt,
                                                    const std::string& file);

}  // namespace fingering::simulate
