#pragma once
// Checkpoints: the engine's complete hot state (particles, forces, neighbour lists with their
// contact springs, clock) plus the driver's bookkeeping, in one binary file written atomically
// (temp file + rename). Restoring it continues the run bit for bit: nothing that influences
// later steps is recomputed. The file ends in an FNV-1a 64 checksum of everything before it,
// and carries the hash of the effective config it was made with.
//
// Layout (little-endian, native doubles): "FINGDEM1", u32 version, then fields in the order of
// save_checkpoint(); each vector as u64 length + raw elements.
#include <cstdint>
#include <filesystem>
#include <string>

#include "fingering/dem/engine.hpp"

namespace fingering::dem {

struct CheckpointInfo {
  std::uint64_t config_hash = 0;
  std::int64_t part_count = 0;  ///< snapshot part files committed
  std::int64_t snapshots_written = 0;
  double dt = 0.0;
  std::string log_rows;  ///< log.csv rows so far (without the header)
};

std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t h = 1469598103934665603ull);

void save_checkpoint(const std::filesystem::path& path,
                     const Engine& engine,
                     const CheckpointInfo& info);
/// Restores into `engine` (which must have been made with the same parameters and particle
/// count); InputError naming the file if it is truncated, corrupt or of another version.
CheckpointInfo load_checkpoint(const std::filesystem::path& path, Engine& engine);
/// Reads only the header fields (for the config check before building an engine) and the
/// particle count.
CheckpointInfo peek_checkpoint(const std::filesystem::path& path, std::size_t* particles);

}  // namespace fingering::dem
