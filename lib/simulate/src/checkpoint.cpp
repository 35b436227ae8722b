#include "fingering/simulate/checkpoint.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "fingering/core/atomic_file.hpp"
#include "fingering/core/error.hpp"

namespace fingering::simulate {
namespace {

constexpr char kMagic[8] = {'F', 'I', 'N', 'G', 'D', 'E', 'M', '1'};
constexpr std::uint32_t kVersion = 4;
// Still read: without the engine's input order (before spatial sorting; the order is the
// identity), and also without the run phase (a vibrating-phase checkpoint).
constexpr std::uint32_t kVersionWithoutOrder = 3;
constexpr std::uint32_t kVersionWithoutPhase = 2;

std::string read_verified(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open the checkpoint");
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string buf = ss.str();
  if (buf.size() < sizeof kMagic + 4 + 8 || std::memcmp(buf.data(), kMagic, sizeof kMagic) != 0)
    throw InputError(path.string() + ": not a fingering checkpoint (or truncated)");
  std::uint64_t stored = 0;
  std::memcpy(&stored, buf.data() + buf.size() - 8, 8);
  if (fnv1a64(buf.data(), buf.size() - 8) != stored)
    throw InputError(path.string() + ": checkpoint is corrupt (checksum mismatch)");
  buf.resize(buf.size() - 8);
  return buf;
}

CheckpointInfo read_header(dem::ByteReader& r, std::uint32_t* version_out = nullptr) {
  r.pos = sizeof kMagic;
  const auto version = r.pod<std::uint32_t>();
  if (version_out != nullptr) *version_out = version;
  if (version != kVersion && version != kVersionWithoutOrder && version != kVersionWithoutPhase)
    throw InputError(r.where + ": checkpoint of another version");
  CheckpointInfo info;
  info.config_hash = r.pod<std::uint64_t>();
  info.part_count = r.pod<std::int64_t>();
  info.snapshots_written = r.pod<std::int64_t>();
  info.dt = r.pod<double>();
  info.log_rows = r.str();
  // The run divides by dt and counts parts from part_count: a crafted value would end the run
  // early (or never) and still say it completed. (That dt is the config's: run.cpp.)
  if (!(std::isfinite(info.dt) && info.dt > 0.0))
    throw InputError(r.where + ": checkpoint's time step is not a positive number");
  if (info.part_count < 0 || info.snapshots_written < 0 || info.part_count > info.snapshots_written)
    throw InputError(r.where + ": checkpoint's snapshot counts are inconsistent");
  if (version != kVersionWithoutPhase) {
    const auto phase = r.pod<std::uint8_t>();
    if (phase > static_cast<std::uint8_t>(RunPhase::kVibrating))
      throw InputError(r.where + ": checkpoint names an unknown run phase");
    info.phase = static_cast<RunPhase>(phase);
    info.rng_state = r.str();
    if ((info.phase == RunPhase::kVibrating) != info.rng_state.empty())
      throw InputError(r.where + ": checkpoint's run phase and random state disagree");
  }
  return info;
}

}  // namespace

void save_checkpoint(const std::filesystem::path& path,
                     const dem::Engine& engine,
                     const CheckpointInfo& info,
                     const Restartable* extra) {
  dem::ByteWriter w;
  w.buf.append(kMagic, sizeof kMagic);
  w.pod(kVersion);
  w.pod(info.config_hash);
  w.pod(info.part_count);
  w.pod(info.snapshots_written);
  w.pod(info.dt);
  w.str(info.log_rows);
  w.pod(static_cast<std::uint8_t>(info.phase));
  w.str(info.rng_state);
  engine.save(w);
  w.pod(static_cast<std::uint8_t>(extra != nullptr ? 1 : 0));
  if (extra != nullptr) extra->save(w, engine);
  w.pod(fnv1a64(w.buf.data(), w.buf.size()));
  AtomicOutput out(path);
  {
    std::ofstream f(out.temp_path(), std::ios::binary);
    f.write(w.buf.data(), static_cast<std::streamsize>(w.buf.size()));
    f.flush();
    if (!f) throw InputError(path.string() + ": cannot write the checkpoint");
  }
  out.commit();
}

CheckpointInfo peek_checkpoint(const std::filesystem::path& path, std::size_t* particles) {
  const std::string buf = read_verified(path);
  dem::ByteReader r{buf, 0, path.string()};
  CheckpointInfo info = read_header(r);
  const auto n = r.pod<std::uint64_t>();
  if (particles) *particles = n;
  return info;
}

CheckpointInfo load_checkpoint(const std::filesystem::path& path,
                               dem::Engine& engine,
                               Restartable* extra) {
  const std::string buf = read_verified(path);
  dem::ByteReader r{buf, 0, path.string()};
  std::uint32_t version = 0;
  CheckpointInfo info = read_header(r, &version);
  engine.restore(r, version == kVersion);
  const bool has_extra = r.pod<std::uint8_t>() != 0;
  if (has_extra != (extra != nullptr))
    throw InputError(path.string() + (has_extra
                                          ? ": checkpoint holds a gas state, the run has none"
                                          : ": checkpoint holds no gas state, the run needs one"));
  if (extra != nullptr) extra->restore(r, engine);
  if (!r.at_end()) throw InputError(path.string() + ": checkpoint lists are inconsistent");
  return info;
}

}  // namespace fingering::simulate
