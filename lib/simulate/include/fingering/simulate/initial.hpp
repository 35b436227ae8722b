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
/// The checks of a poured run before anything is made (config ranges, the bed against the memory
/// limit, the time step, the gas settings; InputError naming the key) and its time step.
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

/// Particles of an --initial file (snapshot `index` of a dump custom or HDF5 file, read through
/// particles::open_snapshots: 0 the first, -1 the last) and the container they sit in.
InitialState read_initial(const std::filesystem::path& path,
                          const Config& c,
                          std::int64_t index = 0);

}  // namespace fingering::simulate
