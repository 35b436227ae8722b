#pragma once
// The run driver of `fingering simulate`: builds the engine from a Config, makes the initial
// state (poured and settled layers, or an --initial file), steps it, and writes the run folder:
//   DIR/config.toml     effective configuration
//   DIR/particles.h5    snapshots with pair and wall contacts (particles::Hdf5SnapshotWriter)
//   DIR/particles.xdmf  ParaView/VisIt description of particles.h5
//   DIR/log.csv         time, energies, contacts, overlap, wall forces, particle-steps/s
//   DIR/checkpoint.bin  last checkpoint (for --resume)
// While running, snapshots go to DIR/.parts/part_NNNNNN.h5 (one per checkpoint interval,
// committed with each checkpoint); the last step merges them into particles.h5.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "fingering/dem/config.hpp"
#include "fingering/dem/engine.hpp"
#include "fingering/dem/gas_coupling.hpp"

namespace fingering::dem {

struct RunOptions {
  std::filesystem::path out_dir;
  std::optional<std::filesystem::path> initial;
  std::int64_t initial_snapshot = 0;  ///< which snapshot of `initial`: 0 first, -1 last
  bool force = false;  ///< overwrite an existing run folder; accept dt above the limit
  bool quiet = false;
  /// Stop (as if killed) after this many steps of the vibrated run; 0: never (tests).
  std::int64_t stop_after_steps = 0;
  /// How messages name the settings (the CLI passes its flags, e.g. "--out").
  struct Names {
    std::string out = "out_dir", resume = "resume", force = "force";
  } names{};
};

struct RunSummary {
  std::size_t particles = 0;
  std::int64_t steps = 0;
  double dt = 0.0;
  double particle_steps_per_s = 0.0;
  std::size_t snapshots = 0;
  double bytes_per_particle = 0.0;  ///< engine memory (state, lists, buffers) at the end
  /// The contact loop that ran (contact_isa_name: avx512x8, avx2x4, avx2, portable, ...).
  std::string contact_loop;
  double wall_s = 0.0;       ///< wall-clock time of the stepping loop (this process)
  double simulated_s = 0.0;  ///< simulated time stepped in this process
  double gas_s = 0.0;        ///< of wall_s: in the gas and coupling (0 without gas)
  GasTiming gas_timing;
};

/// Engine parameters for a config and time step.
EngineParams engine_params(const Config& c, double dt);
/// Largest stable time step the engine accepts without --force: 0.3 x the Rayleigh time of the
/// smallest particle (LIGGGHTS' check/timestep/gran rule of thumb).
double stable_dt_limit(const Config& c, const ParticleState& s);
/// The checks of a poured run before anything is made (config ranges, the bed against the memory
/// limit, the time step, the gas settings; InputError naming the key) and its time step.
double checked_poured_dt(const Config& c, bool force);
/// The initial state from the seed: light layer poured and settled, heavy layer poured on top
/// and settled (vibration off). Returns the engine at t = 0, ready to step.
Engine prepare_poured(const Config& c, double dt, bool quiet);
/// Particles of an --initial file (snapshot `index` of a dump custom or HDF5 file: 0 the first,
/// -1 the last). Sets the container from the file's box where the config did not set it.
ParticleState read_initial(const std::filesystem::path& path, Config& c, std::int64_t index = 0);

RunSummary run_fresh(Config c, const RunOptions& options);
/// Continues DIR from its checkpoint. `check`: a config given beside --resume, which must equal
/// the stored one.
RunSummary run_resume(const std::filesystem::path& dir,
                      const std::optional<Config>& check,
                      const RunOptions& options);

}  // namespace fingering::dem
