#include "fingering/dem/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "fingering/core/atomic_file.hpp"
#include "fingering/core/error.hpp"

namespace fingering::dem {
namespace {

constexpr char kMagic[8] = {'F', 'I', 'N', 'G', 'D', 'E', 'M', '1'};
constexpr std::uint32_t kVersion = 3;
constexpr std::uint32_t kVersionWithoutPhase = 2;  // still read: a vibrating-phase checkpoint

struct Writer {
  std::string buf;
  template <class T>
  void pod(const T& v) {
    buf.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) buf.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void str(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    buf.append(s);
  }
};

struct Reader {
  const std::string& buf;
  std::size_t pos = 0;
  std::string where;
  void need(std::size_t n) {
    if (buf.size() - pos < n) throw InputError(where + ": checkpoint is truncated");
  }
  template <class T>
  T pod() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, buf.data() + pos, sizeof v);
    pos += sizeof v;
    return v;
  }
  template <class T>
  void vec(std::vector<T>& v) {
    const auto n = pod<std::uint64_t>();
    if (n > (buf.size() - pos) / sizeof(T)) throw InputError(where + ": checkpoint is truncated");
    v.resize(n);
    if (n > 0) std::memcpy(v.data(), buf.data() + pos, n * sizeof(T));
    pos += n * sizeof(T);
  }
  std::string str() {
    const auto n = pod<std::uint64_t>();
    need(n);
    std::string s = buf.substr(pos, n);
    pos += n;
    return s;
  }
};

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

CheckpointInfo read_header(Reader& r) {
  r.pos = sizeof kMagic;
  const auto version = r.pod<std::uint32_t>();
  if (version != kVersion && version != kVersionWithoutPhase)
    throw InputError(r.where + ": checkpoint of another version");
  CheckpointInfo info;
  info.config_hash = r.pod<std::uint64_t>();
  info.part_count = r.pod<std::int64_t>();
  info.snapshots_written = r.pod<std::int64_t>();
  info.dt = r.pod<double>();
  info.log_rows = r.str();
  if (version == kVersion) {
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

std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

void save_checkpoint(const std::filesystem::path& path,
                     const Engine& engine,
                     const CheckpointInfo& info,
                     const GasCheckpoint* gas) {
  Writer w;
  w.buf.append(kMagic, sizeof kMagic);
  w.pod(kVersion);
  w.pod(info.config_hash);
  w.pod(info.part_count);
  w.pod(info.snapshots_written);
  w.pod(info.dt);
  w.str(info.log_rows);
  w.pod(static_cast<std::uint8_t>(info.phase));
  w.str(info.rng_state);
  const ParticleState& s = engine.state();
  w.pod(static_cast<std::uint64_t>(s.size()));
  w.pod(engine.step_count());
  w.vec(s.id);
  w.vec(s.species);
  for (const auto* v : {&s.x,
                        &s.y,
                        &s.z,
                        &s.vx,
                        &s.vy,
                        &s.vz,
                        &s.wx,
                        &s.wy,
                        &s.wz,
                        &s.fx,
                        &s.fy,
                        &s.fz,
                        &s.tx,
                        &s.ty,
                        &s.tz,
                        &s.radius,
                        &s.mass,
                        &s.inv_mass,
                        &s.inv_inertia})
    w.vec(*v);
  const NeighborList& l = engine.lists();
  w.vec(l.pair_offset);
  w.vec(l.pair_j);
  w.vec(l.pair_shear);
  w.vec(l.wall_offset);
  w.vec(l.wall_id);
  w.vec(l.wall_shear);
  w.vec(l.ref_x);
  w.vec(l.ref_y);
  w.vec(l.ref_z);
  w.pod(l.ref_offset);
  w.pod(l.builds);
  w.pod(static_cast<std::uint8_t>(gas != nullptr ? 1 : 0));
  if (gas != nullptr) {
    w.pod(gas->last_exchange_step);
    w.vec(gas->void_fraction);
    w.vec(gas->pressure_pa);
    for (const auto& u : gas->face_velocity) w.vec(u);
    w.vec(gas->drag_coefficient);
    w.vec(gas->explicit_force);
    w.vec(gas->external_force);
    w.vec(gas->external_damping);
  }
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
  Reader r{buf, 0, path.string()};
  CheckpointInfo info = read_header(r);
  const auto n = r.pod<std::uint64_t>();
  if (particles) *particles = n;
  return info;
}

CheckpointInfo load_checkpoint(const std::filesystem::path& path,
                               Engine& engine,
                               GasCheckpoint* gas) {
  const std::string buf = read_verified(path);
  Reader r{buf, 0, path.string()};
  CheckpointInfo info = read_header(r);
  const auto n = r.pod<std::uint64_t>();
  ParticleState& s = engine.state();
  engine.set_step(r.pod<std::int64_t>());
  r.vec(s.id);
  r.vec(s.species);
  for (auto* v : {&s.x,
                  &s.y,
                  &s.z,
                  &s.vx,
                  &s.vy,
                  &s.vz,
                  &s.wx,
                  &s.wy,
                  &s.wz,
                  &s.fx,
                  &s.fy,
                  &s.fz,
                  &s.tx,
                  &s.ty,
                  &s.tz,
                  &s.radius,
                  &s.mass,
                  &s.inv_mass,
                  &s.inv_inertia}) {
    r.vec(*v);
    if (v->size() != n) throw InputError(path.string() + ": checkpoint arrays differ in length");
  }
  if (s.id.size() != n || s.species.size() != n)
    throw InputError(path.string() + ": checkpoint arrays differ in length");
  for (std::uint8_t sp : s.species)
    if (sp >= engine.params().species.size())
      throw InputError(path.string() + ": checkpoint names an unknown species");
  NeighborList& l = engine.lists();
  r.vec(l.pair_offset);
  r.vec(l.pair_j);
  r.vec(l.pair_shear);
  r.vec(l.wall_offset);
  r.vec(l.wall_id);
  r.vec(l.wall_shear);
  r.vec(l.ref_x);
  r.vec(l.ref_y);
  r.vec(l.ref_z);
  l.ref_offset = r.pod<double>();
  l.builds = r.pod<std::int64_t>();
  const bool has_gas = r.pod<std::uint8_t>() != 0;
  if (has_gas != (gas != nullptr))
    throw InputError(path.string() + (has_gas
                                          ? ": checkpoint holds a gas state, the run has none"
                                          : ": checkpoint holds no gas state, the run needs one"));
  if (gas != nullptr) {
    gas->last_exchange_step = r.pod<std::int64_t>();
    r.vec(gas->void_fraction);
    r.vec(gas->pressure_pa);
    for (auto& u : gas->face_velocity) r.vec(u);
    r.vec(gas->drag_coefficient);
    r.vec(gas->explicit_force);
    r.vec(gas->external_force);
    r.vec(gas->external_damping);
    if (!gas->external_force.empty() &&
        (gas->external_force.size() != 3 * n || gas->external_damping.size() != n))
      throw InputError(path.string() + ": checkpoint gas arrays differ in length");
  }
  const bool ok =
      l.pair_offset.size() == n + 1 && l.wall_offset.size() == n + 1 &&
      l.pair_offset.back() == l.pair_j.size() && l.pair_shear.size() == 3 * l.pair_j.size() &&
      l.wall_offset.back() == l.wall_id.size() && l.wall_shear.size() == 3 * l.wall_id.size() &&
      l.ref_x.size() == n && r.pos == buf.size();
  if (!ok) throw InputError(path.string() + ": checkpoint lists are inconsistent");
  for (std::uint32_t j : l.pair_j)
    if (j >= n) throw InputError(path.string() + ": checkpoint lists are inconsistent");
  for (std::uint8_t w : l.wall_id)
    if (w >= kWallCount) throw InputError(path.string() + ": checkpoint lists are inconsistent");
  return info;
}

}  // namespace fingering::dem
