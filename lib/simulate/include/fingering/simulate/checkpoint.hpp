#pragma once
// Checkpoints: the engine's complete hot state (Engine::save: particles, forces, neighbour lists
// with their contact springs, clock) plus the run's bookkeeping and the gas coupling's state, in
// one binary file written atomically (temp file + rename). Restoring it continues the run bit for
// bit: nothing that influences later steps is recomputed. The file ends in an FNV-1a 64 checksum of
// everything before it, and carries the hash of the effective config it was made with.
//
// Layout (little-endian, native doubles): "FINGDEM1", u32 version (3: with the run phase; 2 is
// still read, as a vibrating-phase checkpoint), the header fields of CheckpointInfo in the order
// of save_checkpoint() (dem/bytes.hpp: each vector as u64 length + raw elements, each string as
// u64 length + bytes), then Engine::save, then a u8 (1: a gas section follows, written by
// GasCoupling::save), then the checksum. Version 3 adds, after the log
// rows, a u8 phase (RunPhase) and a string: the pour's random generator in the standard text
// form of std::mt19937_64 (settling phases; empty otherwise).
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "fingering/core/hash.hpp"
#include "fingering/dem/bytes.hpp"
#include "fingering/dem/engine.hpp"

namespace fingering::simulate {

/// Where a run stands. The initial state is made in two settling phases (pour a layer, settle
/// it without vibration) before the vibrated run; a checkpoint of a settling phase lets
/// `--resume` continue the settling (docs/generator.md).
enum class RunPhase : std::uint8_t {
  kSettlingLight = 0,  ///< the light layer (the first poured) is settling
  kSettlingHeavy = 1,  ///< the heavy layer, poured on the settled light one, is settling
  kVibrating = 2,      ///< the run proper (snapshots, log rows)
};

struct CheckpointInfo {
  std::uint64_t config_hash = 0;
  RunPhase phase = RunPhase::kVibrating;
  /// Settling phases: the state of the pour's std::mt19937_64 (its standard text form), which
  /// the heavy layer's pour continues from. Empty in the vibrating phase.
  std::string rng_state;
  std::int64_t part_count = 0;  ///< snapshot part files committed
  std::int64_t snapshots_written = 0;
  double dt = 0.0;
  std::string log_rows;  ///< log.csv rows so far (without the header)
};

/// State beside the engine's that later steps depend on (the gas coupling's): saved into the
/// checkpoint's optional section after the engine, restored from it.
class Restartable {
 public:
  virtual ~Restartable() = default;
  virtual void save(dem::ByteWriter& w, const dem::Engine& e) const = 0;
  /// InputError naming r.where when the section does not fit the run.
  virtual void restore(dem::ByteReader& r, dem::Engine& e) = 0;
};

using core::fnv1a64;

void save_checkpoint(const std::filesystem::path& path,
                     const dem::Engine& engine,
                     const CheckpointInfo& info,
                     const Restartable* extra = nullptr);
/// Restores into `engine` (which must have been made with the same parameters) and `extra`;
/// InputError naming the file if it is truncated, corrupt or of another version, or if it holds
/// an extra section and `extra` is null (or none and `extra` is not). The checksum proves no
/// more than that the file was not damaged (anyone can recompute it), so everything is checked
/// as input: a positive finite dt, part count <= snapshots written, and Engine::restore's and
/// the extra section's own checks (lists indexable, values finite; docs/generator.md
/// "Checkpoints are input"). That dt and the step fit the run's config is run_resume's check.
CheckpointInfo load_checkpoint(const std::filesystem::path& path,
                               dem::Engine& engine,
                               Restartable* extra = nullptr);
/// Reads only the header fields (for the config check before building an engine) and the
/// particle count.
CheckpointInfo peek_checkpoint(const std::filesystem::path& path, std::size_t* particles);

}  // namespace fingering::simulate
