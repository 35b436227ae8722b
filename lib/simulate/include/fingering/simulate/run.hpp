#pragma once
// A run of `fingering simulate`: builds the engine from a Config (setup.hpp), makes the initial
// state (initial.hpp: poured and settled layers, or an --initial file), steps it with the
// driver (driver.hpp; hooks: the gas, the log, the snapshots, the checkpoints), and writes the
// run folder:
//   DIR/config.toml     effective configuration
//   DIR/particles.h5    snapshots with pair and wall contacts (particles::Hdf5SnapshotWriter)
//   DIR/particles.xdmf  ParaView/VisIt description of particles.h5
//   DIR/log.csv         time, energies, contacts, overlap, wall forces, particle-steps/s
//   DIR/checkpoint.bin  last checkpoint (for --resume)
//   DIR/complete        written last: the run is complete (one line: snapshots, steps)
//   DIR/.lock           flock'd while a run or resume writes into DIR (a second is refused)
// While running, snapshots go to DIR/.parts/part_NNNNNN.h5 (one per checkpoint interval,
// committed with each checkpoint); the last step merges them into particles.h5
// (particles/snapshot_sink.hpp), writes the marker, then removes the parts. A folder without the
// marker is not complete: --resume finishes it (from the final checkpoint, the merge again).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "fingering/core/progress.hpp"
#include "fingering/simulate/config.hpp"
#include "fingering/simulate/gas_coupling.hpp"

namespace fingering::simulate {

struct RunOptions {
  std::filesystem::path out_dir;
  std::optional<std::filesystem::path> initial;
  std::int64_t initial_snapshot = 0;  ///< which snapshot of `initial`: 0 first, -1 last
  bool force = false;                 ///< overwrite an existing run folder (nothing else)
  bool unstable_dt = false;           ///< accept dt_s above the stability limit (choose_dt)
  bool quiet = false;
  /// How the steps' progress is drawn (Progress::resolve with quiet: kAuto is a bar on a
  /// terminal, lines in a batch job). The settling phases follow kAuto, or draw nothing with
  /// kNone.
  ProgressMode progress = ProgressMode::kAuto;
  /// Stop (as if killed) after this many steps of the vibrated run; 0: never (tests).
  std::int64_t stop_after_steps = 0;
  /// Stop (as if killed) after the merge, before the completion marker (tests).
  bool stop_before_marker = false;
  /// How messages name the settings (the command passes its flags, e.g. "--out").
  struct Names {
    std::string out = "out_dir", resume = "resume", force = "force", unstable_dt = "unstable_dt";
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

/// The completion marker's name in the run folder.
inline constexpr const char* kCompleteMarker = "complete";
/// Whether DIR holds a complete run (its marker; or, for a folder made before the marker,
/// particles.h5 and particles.xdmf without .parts).
bool run_is_complete(const std::filesystem::path& dir);
/// Of a complete run in DIR, removes what a stop after its marker left (.parts, hidden
/// temporary files): --resume does it for one run, a sweep's resume for each complete run.
/// Only while holding the folder's lock.
void tidy_complete_run(const std::filesystem::path& dir);

/// A fresh run's config after every check it needs before anything is written (the config's
/// ranges, the --initial file and its overlaps, the memory of the bed and of the neighbour lists,
/// the time step, the gas, every step count): the config as the run takes it (an --initial
/// file's box applied), its time step, and the engine of the --initial particles (null for a
/// poured run, which pours once the folder exists).
struct CheckedRun {
  Config config;
  double dt = 0.0;
  std::unique_ptr<dem::Engine> initial;
};
/// The checks of run_fresh (InputError naming the key, flag or file); --print-config runs them.
CheckedRun check_fresh_run(Config c, const RunOptions& options);

RunSummary run_fresh(Config c, const RunOptions& options);
/// Continues DIR from its checkpoint. `check`: a config given beside --resume, which must equal
/// the stored one.
RunSummary run_resume(const std::filesystem::path& dir,
                      const std::optional<Config>& check,
                      const RunOptions& options);

}  // namespace fingering::simulate
