// The DEM stepping loop alone, for load-independent profiles (valgrind --tool=callgrind; the
// `fingering` executable cannot run under valgrind 3.19 here: a library it links uses rdtscp).
// It links the engine (lib/dem) and what the engine links (core, particles), nothing of the run.
//   fingering_dem_step_bench CONFIG.toml SETTLED.h5 STEPS
//   [auto|portable|avx2|avx2fma|avx2x4|avx512x8]
// CONFIG: a `fingering simulate` config; the bench reads the engine's keys of it (threads,
// gravity_m_per_s2, skin_m, container.*, vibration.*, contact.*, wall.*: dem/settings.hpp) and
// dt_s, and passes over the others (a key it reads and the file lacks: the engine's default).
// SETTLED: its first snapshot (any format particles::open_snapshots reads), particles of
// species 0, 1, ... in the order of their types; the container's box where CONFIG does not set
// it, as `fingering simulate --initial` does. Primes the engine, runs STEPS steps and prints
// particle-steps/s, the list builds, the build of the contact loop (the last argument picks it;
// default auto) and a checksum of the final state (to compare builds: equal checksums,
// bit-identical states).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "fingering/core/hash.hpp"
#include "fingering/core/settings.hpp"
#include "fingering/dem/engine.hpp"
#include "fingering/dem/settings.hpp"
#include "fingering/particles/snapshot_source.hpp"

namespace {

using namespace fingering;

/// What the bench reads of a config: the engine's sections and the time step.
struct BenchSettings {
  dem::EngineSettings engine;
  dem::ContainerGeometry container;
  dem::ParticleContact contact;
  dem::WallContact wall;
  double dt_s = 1e-5;
};

template <class F>
void for_each_field(BenchSettings& b, F&& f) {
  f(core::FieldInfo{"dt_s", "s", "time step of the bench (a config's dt_s, > 0)", 0, 1, true},
    core::FieldRef{&b.dt_s});
  dem::for_each_field(b.engine, f);
  dem::for_each_field(b.container, f);
  dem::for_each_field(b.contact, f);
  dem::for_each_field(b.wall, f);
}

struct Bed {
  dem::ParticleState particles;
  std::vector<dem::SpeciesType> species;
};

/// The first snapshot's particles; the container keys CONFIG did not set from its box.
Bed read_bed(const std::string& path, dem::ContainerGeometry& g, const std::set<std::string>& set) {
  const auto source = particles::open_snapshots({path});
  particles::Frame f;
  if (!source->next(f)) throw std::runtime_error(path + ": no snapshots");
  const particles::Snapshot& snap = f.snapshot;
  if (!snap.has_type() || !snap.has_radius() || (!snap.has_mass() && !snap.has_density()))
    throw std::runtime_error(path + ": expected particles with type, radius and mass or density");
  auto pick = [&](const char* key, double& value, double file_value) {
    if (!set.count(key)) value = file_value;
  };
  pick("container.x0_m", g.x0, snap.box.lo.x());
  pick("container.y0_m", g.y0, snap.box.lo.y());
  pick("container.z0_m", g.z0, snap.box.lo.z());
  pick("container.width_m", g.width, snap.box.hi.x() - snap.box.lo.x());
  pick("container.depth_m", g.depth, snap.box.hi.y() - snap.box.lo.y());
  pick("container.height_m", g.height, snap.box.hi.z() - snap.box.lo.z());
  if (!set.count("container.periodic_x")) g.periodic_x = snap.box.periodic[0];
  std::vector<int> types(snap.type.begin(), snap.type.end());
  std::sort(types.begin(), types.end());
  types.erase(std::unique(types.begin(), types.end()), types.end());
  Bed bed;
  for (std::size_t i = 0; i < snap.size(); ++i) {
    const auto sp = static_cast<std::size_t>(
        std::lower_bound(types.begin(), types.end(), snap.type[i]) - types.begin());
    const double r = snap.radius_m[i];
    const double m = snap.has_mass()
                         ? snap.mass_kg[i]
                         : snap.density_kg_per_m3[i] * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    if (bed.species.size() <= sp) bed.species.resize(sp + 1);
    bed.species[sp] = {types[sp], m / (4.0 / 3.0 * std::numbers::pi * r * r * r)};
    const Eigen::Vector3d& p = snap.position_m[i];
    bed.particles.push(snap.id[i], static_cast<std::uint8_t>(sp), p.x(), p.y(), p.z(), r, m);
    if (snap.has_velocity()) {
      bed.particles.vx[i] = snap.velocity_m_per_s[i].x();
      bed.particles.vy[i] = snap.velocity_m_per_s[i].y();
      bed.particles.vz[i] = snap.velocity_m_per_s[i].z();
    }
    if (snap.has_omega()) {
      bed.particles.wx[i] = snap.omega_rad_per_s[i].x();
      bed.particles.wy[i] = snap.omega_rad_per_s[i].y();
      bed.particles.wz[i] = snap.omega_rad_per_s[i].z();
    }
  }
  if (bed.particles.size() == 0) throw std::runtime_error(path + ": no particles");
  return bed;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace fingering::dem;
  const std::string isa_name = argc == 5 ? argv[4] : "auto";
  ContactIsa isa = ContactIsa::kAuto;
  if (isa_name == "portable") isa = ContactIsa::kPortable;
  if (isa_name == "avx2") isa = ContactIsa::kAvx2;
  if (isa_name == "avx2fma") isa = ContactIsa::kAvx2Fma;
  if (isa_name == "avx2x4") isa = ContactIsa::kAvx2x4;
  if (isa_name == "avx512x8") isa = ContactIsa::kAvx512x8;
  if ((argc != 4 && argc != 5) || (isa == ContactIsa::kAuto && isa_name != "auto")) {
    std::fprintf(
        stderr,
        "usage: %s CONFIG.toml SETTLED.h5 STEPS [auto|portable|avx2|avx2fma|avx2x4|avx512x8]\n",
        argv[0]);
    return 2;
  }
  try {
    BenchSettings b;
    std::set<std::string> set;
    fingering::core::load_known_toml_keys(fingering::core::field_table(b), argv[1], set);
    Bed bed = read_bed(argv[2], b.container, set);
    const long steps = std::atol(argv[3]);
    EngineParams p = engine_params(b.engine, b.container, b.contact, b.wall, bed.species, b.dt_s);
    p.contact_isa = isa;
    Engine e(p, std::move(bed.particles));
    e.prime();
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < steps; ++k) e.step(false);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double n = static_cast<double>(e.state().size());
    const ParticleState& st = e.state();
    std::uint64_t sum = 1469598103934665603ull;
    for (const auto* v : {&st.x, &st.y, &st.z, &st.vx, &st.vy, &st.vz, &st.wx, &st.wy, &st.wz})
      sum = fingering::core::fnv1a64(v->data(), v->size() * sizeof(double), sum);
    std::printf(
        "%zu particles, %ld steps, %.3g particle-steps/s, %lld list builds, %zu bytes/particle, "
        "contact loop %s, state checksum %016llx\n",
        e.state().size(),
        steps,
        n * static_cast<double>(steps) / secs,
        static_cast<long long>(e.lists().builds),
        e.bytes() / e.state().size(),
        contact_isa_name(e.contact_isa()),
        static_cast<unsigned long long>(sum));
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "%s: %s\n", argv[0], ex.what());
    return 2;
  }
  return 0;
}
