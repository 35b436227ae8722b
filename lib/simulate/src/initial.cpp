// The initial state of a run: layers poured and settled (the settling steps through the same
// driver as the run, with a progress bar and the settling checkpoints as its hooks), or an
// --initial file read through particles::open_snapshots.
#include "fingering/simulate/initial.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <locale>
#include <numbers>
#include <sstream>

#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/core/progress.hpp"
#include "fingering/dem/insertion.hpp"
#include "fingering/particles/format.hpp"
#include "fingering/particles/snapshot_source.hpp"
#include "fingering/simulate/driver.hpp"
#include "fingering/simulate/gas_coupling.hpp"
#include "fingering/simulate/setup.hpp"

namespace fingering::simulate {
namespace fs = std::filesystem;
using dem::Engine;
using dem::ParticleState;

namespace {

/// Saves a settling checkpoint every `every` steps before `last`.
class SettleCheckpointHook : public Hook {
 public:
  SettleCheckpointHook(const SettleCheckpoint& save,
                       RunPhase phase,
                       const std::mt19937_64& rng,
                       std::int64_t every,
                       std::int64_t last)
      : save_(save), phase_(phase), rng_(rng), every_(every), last_(last) {}
  bool after_step(Engine& e) override {
    if (e.step_count() % every_ == 0 && e.step_count() < last_) save_(e, phase_, rng_);
    return false;
  }

 private:
  const SettleCheckpoint& save_;
  RunPhase phase_;
  const std::mt19937_64& rng_;
  std::int64_t every_, last_;
};

class AdvanceProgress : public Hook {
 public:
  explicit AdvanceProgress(Progress& p) : p_(p) {}
  bool after_step(Engine&) override {
    p_.advance();
    return false;
  }

 private:
  Progress& p_;
};

std::string rng_text(const std::mt19937_64& rng) {
  std::ostringstream o;
  o.imbue(std::locale::classic());  // plain digits whatever the global locale
  o << rng;
  return o.str();
}

}  // namespace

Engine pour_and_settle(const Config& c,
                       double dt,
                       ProgressMode progress_mode,
                       std::mt19937_64& rng,
                       std::uint8_t first,
                       std::unique_ptr<Engine> e,
                       const SettleCheckpoint& save) {
  const dem::EngineParams still = settling_params(c, dt);
  const std::int64_t settle = step_count(c.insertion.settle_time_s, dt, "insertion.settle_time_s");
  const std::int64_t ckpt_every =
      steps_per(c.run.checkpoint_interval_s, dt, "checkpoint_interval_s");
  const SpeciesConfig* layers[2] = {&c.light, &c.heavy};
  for (std::uint8_t sp = first; sp < 2; ++sp) {
    const SpeciesConfig& cfg = *layers[sp];
    if (cfg.layer_height_m <= 0.0) continue;
    const RunPhase phase = sp == 0 ? RunPhase::kSettlingLight : RunPhase::kSettlingHeavy;
    if (sp != first || !e) {  // pour this layer on what has settled so far
      const dem::LayerSpec spec = layer_spec(c, cfg, sp);
      double z_start = c.container.z0;
      ParticleState s;
      if (e) {
        s = e->state_in_input_order();  // the new engine's input order: as poured
        for (std::size_t i = 0; i < s.size(); ++i)
          z_start = std::max(z_start, s.z[i] + s.radius[i]);
      }
      dem::pour_layer(s, spec, still.container, z_start, rng);
      e = std::make_unique<Engine>(still, s);
      e->prime();
      if (save) save(*e, phase, rng);
    }
    Progress progress(sp == 0 ? "settling light layer" : "settling heavy layer",
                      static_cast<std::size_t>(settle),
                      Progress::resolve(progress_mode, false));
    progress.advance(static_cast<std::size_t>(std::min(e->step_count(), settle)));
    Driver driver;
    AdvanceProgress bar(progress);
    driver.add(bar);
    SettleCheckpointHook checkpoints(save, phase, rng, ckpt_every, settle);
    if (save) driver.add(checkpoints);
    driver.run(*e, settle);
    progress.finish();
  }
  if (!e)
    throw InputError("light.layer_height_m, heavy.layer_height_m: both are 0, nothing to simulate");
  if (c.insertion.friction >= 0.0) {
    // The run's friction from t = 0: an engine with the run's parameters on the settled
    // particles. Its contacts start without tangential history, as a restart from the settled
    // state (--initial) would; the normal forces, which hold the bed up, are unchanged.
    Engine run(engine_params(c, dt), e->state_in_input_order());
    run.prime();
    return run;
  }
  e->set_container(c.container);
  e->set_step(0);
  e->prime();
  return std::move(*e);
}

SettleCheckpoint settling_checkpoints(const fs::path& path, const CheckpointInfo& base) {
  return [path, base](const Engine& e, RunPhase phase, const std::mt19937_64& rng) {
    CheckpointInfo info = base;
    info.phase = phase;
    info.rng_state = rng_text(rng);
    save_checkpoint(path, e, info);
  };
}

Engine prepare_poured(const Config& c, double dt, bool quiet) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(c.run.seed));
  return pour_and_settle(
      c, dt, quiet ? ProgressMode::kNone : ProgressMode::kAuto, rng, 0, nullptr, nullptr);
}

double checked_poured_dt(const Config& c, bool force, const std::string& force_name) {
  validate(c);
  require_bed_fits(c);
  require_lists_fit(c, nullptr);
  const double dt = choose_dt(c, nullptr, force, force_name);
  if (c.gas.enabled) validate_gas(c, dt, largest_diameter(c, nullptr));
  return dt;
}

namespace {

/// Snapshot `index` of the file (>= 0 from the first, < 0 from the last), read in one pass.
particles::Snapshot pick_snapshot(const fs::path& path, std::int64_t index) {
  require_regular_file(path, "a dump custom or HDF5 snapshot file");
  if (particles::detect_format(path) == particles::ParticleFormat::kDumpLocal)
    throw InputError(path.string() +
                     ": a dump local holds contacts, not particles (expected a dump custom or HDF5 "
                     "snapshot file)");
  const auto source = particles::open_snapshots({path});
  // From the end: the last |index| frames are kept while the file streams by.
  const std::size_t keep = index < 0 ? static_cast<std::size_t>(-index) : 1;
  std::deque<particles::Snapshot> kept;
  std::int64_t n = 0;
  particles::Frame f;
  while ((index < 0 || n <= index) && source->next(f)) {
    ++n;
    kept.push_back(std::move(f.snapshot));
    if (kept.size() > keep) kept.pop_front();
    f = particles::Frame{};
  }
  if (n == 0) throw InputError(path.string() + ": no snapshots");
  if (index < 0 ? n + index < 0 : index >= n)
    throw InputError(path.string() + ": snapshot " + std::to_string(index) +
                     " requested, the file has " + std::to_string(n) + " (0 to " +
                     std::to_string(n - 1) + ", or -1 to -" + std::to_string(n) + ")");
  return std::move(index < 0 ? kept.front() : kept.back());
}

std::string g3(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

/// One particle of an --initial file, beyond what the snapshot reader checks (finite, radius and
/// mass > 0): values that pass that but blow up a run at its first steps, or that the run's
/// writer refuses at step 0 after the folder was made (issue 23 #3). Bounds as generous as the
/// config's: a density of osmium is 22,600 kg/m^3, a rifle bullet flies at ~1,000 m/s.
void check_particle(const particles::Snapshot& snap,
                    std::size_t i,
                    double r,
                    double m,
                    const Config& c,
                    const std::string& w) {
  const std::string who = w + ": particle " + std::to_string(snap.id[i]);
  if (snap.id[i] < 0)
    throw InputError(who + " has a negative id (expected ids >= 0, as LIGGGHTS writes them)");
  const double rho = m / (4.0 / 3.0 * std::numbers::pi * r * r * r);
  if (!(rho > 0.0 && rho <= kMaxParticleDensity))
    throw InputError(who + ": its " + (snap.has_mass() ? "mass " + g3(m) + " kg" : "density") +
                     " and radius " + g3(r) + " m give a density of " + g3(rho) +
                     " kg/m^3, expected (0, " + g3(kMaxParticleDensity) + "]");
  const double d = 2.0 * r;
  if (!(d < c.container.width && d < c.container.depth && d < c.container.height))
    throw InputError(who + ": its diameter " + g3(d) +
                     " m does not fit the container (width, depth, height " +
                     g3(c.container.width) + ", " + g3(c.container.depth) + ", " +
                     g3(c.container.height) + " m)");
  if (snap.has_velocity() && !(snap.velocity_m_per_s[i].stableNorm() <= kMaxParticleSpeed))
    throw InputError(who + ": its speed " + g3(snap.velocity_m_per_s[i].stableNorm()) +
                     " m/s is above " + g3(kMaxParticleSpeed) + " m/s (columns vx, vy, vz)");
  if (snap.has_omega() && !(snap.omega_rad_per_s[i].stableNorm() * r <= kMaxParticleSpeed))
    throw InputError(
        who + ": its surface speed |omega| r = " + g3(snap.omega_rad_per_s[i].stableNorm() * r) +
        " m/s is above " + g3(kMaxParticleSpeed) + " m/s (columns omegax, omegay, omegaz)");
}

/// The container the box of the file gives, where the config did not set it.
InitialBox box_of(const particles::Snapshot& snap, const Config& c, const std::string& w) {
  InitialBox b;
  auto pick = [&](const char* key, double config_value, double file_value) {
    return c.explicitly_set.count(key) ? config_value : file_value;
  };
  b.x0_m = pick("container.x0_m", c.container.x0, snap.box.lo.x());
  b.y0_m = pick("container.y0_m", c.container.y0, snap.box.lo.y());
  b.z0_m = pick("container.z0_m", c.container.z0, snap.box.lo.z());
  b.width_m = pick("container.width_m", c.container.width, snap.box.hi.x() - snap.box.lo.x());
  b.depth_m = pick("container.depth_m", c.container.depth, snap.box.hi.y() - snap.box.lo.y());
  b.height_m = pick("container.height_m", c.container.height, snap.box.hi.z() - snap.box.lo.z());
  b.periodic_x = c.explicitly_set.count("container.periodic_x") ? c.container.periodic_x
                                                                : snap.box.periodic[0];
  // The config's container.x0_m, y0_m, z0_m are bounded (dem::kMaxOffset: x0 = 1e300 made the
  // walls coincide in double); a file's box is held to the same.
  for (const double v : {b.x0_m, b.y0_m, b.z0_m})
    if (!(std::fabs(v) <= dem::kMaxOffset))
      throw InputError(w + ": the box's corner (" + g3(b.x0_m) + ", " + g3(b.y0_m) + ", " +
                       g3(b.z0_m) + ") m lies more than " + g3(dem::kMaxOffset) +
                       " m from the origin (set container.x0_m, y0_m, z0_m)");
  if (!(b.width_m > 0) || !(b.depth_m > 0) || !(b.height_m > 0))
    throw InputError(w + ": the box is empty; set container.width_m, depth_m and height_m");
  // As the corner: a box of 1e300 m from the file ran with exit 0 (the cell list, clamped to
  // the particles, never noticed; the gas grid would not fit).
  for (const double v : {b.width_m, b.depth_m, b.height_m})
    if (!(v <= 2.0 * dem::kMaxOffset))
      throw InputError(w + ": the box (" + g3(b.width_m) + " x " + g3(b.depth_m) + " x " +
                       g3(b.height_m) + " m) is more than " + g3(2.0 * dem::kMaxOffset) +
                       " m on a side (set container.width_m, depth_m, height_m)");
  return b;
}

/// Largest overlap relative to the smaller radius, and where (for the --initial check).
std::pair<double, std::string> worst_overlap(const Engine& e) {
  const ParticleState& s = e.state();
  const dem::NeighborList& l = e.lists();
  const dem::ContainerGeometry& g = e.container().geometry();
  double worst = 0.0;
  std::string where;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::size_t k = l.pair_offset[i]; k < l.pair_offset[i + 1]; ++k) {
      const std::uint32_t j = l.pair_j[k];
      double dx = s.x[i] - s.x[j];
      if (g.periodic_x) dx -= g.width * std::round(dx / g.width);
      const double dy = s.y[i] - s.y[j], dz = s.z[i] - s.z[j];
      const double delta = s.radius[i] + s.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      const double f = delta / std::min(s.radius[i], s.radius[j]);
      if (f > worst) {
        worst = f;
        where = "particles " + std::to_string(s.id[i]) + " and " + std::to_string(s.id[j]);
      }
    }
    for (std::size_t k = l.wall_offset[i]; k < l.wall_offset[i + 1]; ++k) {
      const int w = l.wall_id[k];
      const dem::Plane& p = e.container().plane(w);
      const double pos = p.axis == 0 ? s.x[i] : (p.axis == 1 ? s.y[i] : s.z[i]);
      const double delta = s.radius[i] - p.sign * (pos - e.container().position(w, e.time()));
      const double f = delta / s.radius[i];
      if (f > worst) {
        worst = f;
        where = "particle " + std::to_string(s.id[i]) + " and wall " + dem::wall_name(w);
      }
    }
  }
  return {worst, where};
}

}  // namespace

void InitialBox::apply(Config& c) const {
  c.container.x0 = x0_m;
  c.container.y0 = y0_m;
  c.container.z0 = z0_m;
  c.container.width = width_m;
  c.container.depth = depth_m;
  c.container.height = height_m;
  c.container.periodic_x = periodic_x;
}

InitialState read_initial(const fs::path& path, const Config& config, std::int64_t index) {
  const particles::Snapshot snap = pick_snapshot(path, index);
  const std::string w = snap.source.empty() ? path.string() : snap.source;
  if (snap.size() == 0) throw InputError(w + ": the snapshot has no particles");
  if (!snap.has_type()) throw InputError(w + ": the particles have no type column");
  if (!snap.has_radius()) throw InputError(w + ": the particles have no radius or diameter column");
  if (!snap.has_mass() && !snap.has_density())
    throw InputError(w + ": the particles have neither mass nor density");
  InitialState out;
  out.box = box_of(snap, config, w);
  Config c = config;
  out.box.apply(c);
  ParticleState& s = out.particles;
  for (std::size_t i = 0; i < snap.size(); ++i) {
    std::uint8_t sp = 0;
    if (snap.type[i] == c.light.type)
      sp = 0;
    else if (snap.type[i] == c.heavy.type)
      sp = 1;
    else
      throw InputError(w + ": particle " + std::to_string(snap.id[i]) + " has type " +
                       std::to_string(snap.type[i]) + ", expected light.type " +
                       std::to_string(c.light.type) + " or heavy.type " +
                       std::to_string(c.heavy.type));
    const double r = snap.radius_m[i];
    const double m = snap.has_mass()
                         ? snap.mass_kg[i]
                         : snap.density_kg_per_m3[i] * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const Eigen::Vector3d& p = snap.position_m[i];
    check_particle(snap, i, r, m, c, w);
    // Open sides (a periodic x, no lid) are bounded too, by dem::kMaxOffset beyond the box:
    // z = 1e300 above a lidless box ran with exit 0 (a grain that never lands).
    const double slack_x = c.container.periodic_x ? dem::kMaxOffset : 0.0;
    const double top =
        c.container.z0 + c.container.height + (c.container.lid ? 0.0 : dem::kMaxOffset);
    const bool inside = p.x() >= c.container.x0 - slack_x &&
                        p.x() <= c.container.x0 + c.container.width + slack_x &&
                        p.y() >= c.container.y0 && p.y() <= c.container.y0 + c.container.depth &&
                        p.z() >= c.container.z0 && p.z() <= top;
    if (!inside)
      throw InputError(w + ": particle " + std::to_string(snap.id[i]) +
                       " lies outside the container");
    s.push(snap.id[i], sp, p.x(), p.y(), p.z(), r, m);
    if (snap.has_velocity()) {
      s.vx[i] = snap.velocity_m_per_s[i].x();
      s.vy[i] = snap.velocity_m_per_s[i].y();
      s.vz[i] = snap.velocity_m_per_s[i].z();
    }
    if (snap.has_omega()) {
      s.wx[i] = snap.omega_rad_per_s[i].x();
      s.wy[i] = snap.omega_rad_per_s[i].y();
      s.wz[i] = snap.omega_rad_per_s[i].z();
    }
  }
  if (s.size() == 0) throw InputError(w + ": no particles");
  return out;
}

std::unique_ptr<Engine> checked_initial_engine(const Config& c,
                                               ParticleState particles,
                                               double dt,
                                               const std::string& file) {
  require_lists_fit(c, &particles, file);
  auto e = std::make_unique<Engine>(engine_params(c, dt), std::move(particles));
  e->prime();
  const auto [worst, where] = worst_overlap(*e);
  if (worst > c.insertion.max_overlap_fraction)
    throw InputError(file + ": " + where + " overlap by " + g3(worst) +
                     " of the smaller radius (more than insertion.max_overlap_fraction = " +
                     number_text(c.insertion.max_overlap_fraction) + ")");
  return e;
}

}  // namespace fingering::simulate
