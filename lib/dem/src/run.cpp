#include "fingering/dem/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <locale>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>
#include <vector>

#include "fingering/core/atomic_file.hpp"
#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/core/progress.hpp"
#include "fingering/dem/checkpoint.hpp"
#include "fingering/dem/gas_coupling.hpp"
#include "fingering/dem/insertion.hpp"
#include "fingering/particles/dump_custom.hpp"
#include "fingering/particles/format.hpp"
#include "fingering/particles/hdf5_snapshots.hpp"

namespace fingering::dem {
namespace fs = std::filesystem;
namespace {

std::int64_t every(double interval, double dt) {
  return std::max<std::int64_t>(1, std::llround(interval / dt));
}

std::uint64_t config_hash(const Config& c) {
  const std::string t = to_toml(c);
  return fnv1a64(t.data(), t.size());
}

std::string part_name(std::int64_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "part_%06lld.h5", static_cast<long long>(k));
  return buf;
}

const char* kLogHeader =
    "time_s,kinetic_energy_j,contacts,wall_contacts,max_overlap_m,bottom_fz_n,lid_fz_n,"
    "x_lo_fx_n,x_hi_fx_n,y_lo_fy_n,y_hi_fy_n,particle_steps_per_s\n";

std::string log_row(const Engine& e, double rate) {
  const Diagnostics d = e.diagnostics();
  char buf[512];
  std::snprintf(buf,
                sizeof buf,
                "%.9g,%.9g,%zu,%zu,%.6g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.4g\n",
                e.time(),
                d.kinetic_energy,
                d.contacts,
                d.wall_contacts,
                d.max_overlap,
                d.wall_force[4][2],
                d.wall_force[5][2],
                d.wall_force[0][0],
                d.wall_force[1][0],
                d.wall_force[2][1],
                d.wall_force[3][1],
                rate);
  return buf;
}

/// Largest overlap relative to the smaller radius, and where (for the --initial check).
std::pair<double, std::string> worst_overlap(const Engine& e) {
  const ParticleState& s = e.state();
  const NeighborList& l = e.lists();
  const ContainerGeometry& g = e.container().geometry();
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
      const Plane& p = e.container().plane(w);
      const double pos = p.axis == 0 ? s.x[i] : (p.axis == 1 ? s.y[i] : s.z[i]);
      const double delta = s.radius[i] - p.sign * (pos - e.container().position(w, e.time()));
      const double f = delta / s.radius[i];
      if (f > worst) {
        worst = f;
        where = "particle " + std::to_string(s.id[i]) + " and wall " + wall_name(w);
      }
    }
  }
  return {worst, where};
}

/// One gas grid of the XDMF file: cell data on a 3DCoRectMesh (ParaView: "Cell Data").
struct GasXdmf {
  std::size_t snapshot = 0;  ///< index of the snapshot group holding /gas
  double time = 0.0;
  particles::GasFields grid;  ///< cells, origin and spacing (values not needed)
};

std::string xdmf_text(const std::vector<double>& times,
                      std::size_t n,
                      const std::vector<GasXdmf>& gas) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
       "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  auto item = [&](const char* path_in_group,
                  std::size_t k,
                  const char* dims,
                  const char* type,
                  int precision) {
    char g[64];
    std::snprintf(g, sizeof g, "/snapshots/%06zu/", k);
    x << "     <DataItem Dimensions=\"" << dims << "\" NumberType=\"" << type << "\" Precision=\""
      << precision << "\" Format=\"HDF\">particles.h5:" << g << path_in_group << "</DataItem>\n";
  };
  const std::string n1 = std::to_string(n), n3 = n1 + " 3";
  for (std::size_t k = 0; k < times.size(); ++k) {
    x << "   <Grid Name=\"step" << k << "\" GridType=\"Uniform\">\n";
    char t[64];
    std::snprintf(t, sizeof t, "%.17g", times[k]);
    x << "    <Time Value=\"" << t << "\"/>\n";
    x << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n";
    x << "    <Geometry GeometryType=\"XYZ\">\n";
    item("position", k, n3.c_str(), "Float", 8);
    x << "    </Geometry>\n";
    const struct {
      const char* name;
      const char* kind;
      bool vec;
      const char* type;
      int precision;
    } attrs[] = {{"velocity", "Vector", true, "Float", 8},
                 {"omega", "Vector", true, "Float", 8},
                 {"force", "Vector", true, "Float", 8},
                 {"radius", "Scalar", false, "Float", 8},
                 {"type", "Scalar", false, "Int", 4},
                 {"id", "Scalar", false, "Int", 8}};
    for (const auto& a : attrs) {
      x << "    <Attribute Name=\"" << a.name << "\" AttributeType=\"" << a.kind
        << "\" Center=\"Node\">\n";
      item(a.name, k, a.vec ? n3.c_str() : n1.c_str(), a.type, a.precision);
      x << "    </Attribute>\n";
    }
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n";
  if (!gas.empty()) {
    x << "  <Grid Name=\"gas\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const GasXdmf& g : gas) {
      const auto& c = g.grid.cells;
      const std::string cells =
          std::to_string(c[2]) + " " + std::to_string(c[1]) + " " + std::to_string(c[0]);
      const std::string nodes = std::to_string(c[2] + 1) + " " + std::to_string(c[1] + 1) + " " +
                                std::to_string(c[0] + 1);
      char buf[256];
      std::snprintf(buf, sizeof buf, "%.17g", g.time);
      x << "   <Grid Name=\"gas" << g.snapshot << "\" GridType=\"Uniform\">\n";
      x << "    <Time Value=\"" << buf << "\"/>\n";
      x << "    <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" << nodes << "\"/>\n";
      x << "    <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n";
      std::snprintf(buf,
                    sizeof buf,
                    "%.17g %.17g %.17g",
                    g.grid.origin_m.z(),
                    g.grid.origin_m.y(),
                    g.grid.origin_m.x());
      x << "     <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
           "Format=\"XML\">"
        << buf << "</DataItem>\n";
      std::snprintf(buf,
                    sizeof buf,
                    "%.17g %.17g %.17g",
                    g.grid.spacing_m.z(),
                    g.grid.spacing_m.y(),
                    g.grid.spacing_m.x());
      x << "     <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
           "Format=\"XML\">"
        << buf << "</DataItem>\n";
      x << "    </Geometry>\n";
      char path[64];
      std::snprintf(path, sizeof path, "/snapshots/%06zu/gas/", g.snapshot);
      for (const auto& [name, vec] : {std::pair<const char*, bool>{"void_fraction", false},
                                      {"pressure", false},
                                      {"velocity", true}}) {
        x << "    <Attribute Name=\"gas_" << name << "\" AttributeType=\""
          << (vec ? "Vector" : "Scalar") << "\" Center=\"Cell\">\n";
        x << "     <DataItem Dimensions=\"" << cells << (vec ? " 3" : "")
          << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">particles.h5:" << path << name
          << "</DataItem>\n";
        x << "    </Attribute>\n";
      }
      x << "   </Grid>\n";
    }
    x << "  </Grid>\n";
  }
  x << " </Domain>\n</Xdmf>\n";
  return x.str();
}

/// Steps the engine to the end of the run, writing snapshots, log rows and checkpoints.
RunSummary drive(Engine& e,
                 const Config& c,
                 const fs::path& dir,
                 CheckpointInfo info,
                 const RunOptions& opt,
                 bool initial_snapshot,
                 GasCoupling* gas) {
  const double dt = info.dt;
  const std::int64_t total = std::llround(c.duration_s / dt);
  const std::int64_t snap_every = every(c.snapshot_interval_s, dt);
  const std::int64_t log_every = every(c.log_interval_s, dt);
  const std::int64_t ckpt_every = every(c.checkpoint_interval_s, dt);
  const fs::path parts = dir / ".parts";
  fs::create_directories(parts);
  particles::Hdf5WriteOptions wopt;
  wopt.compression_level = static_cast<int>(c.output_compression_level);
  wopt.creator = "fingering simulate";
  std::unique_ptr<particles::Hdf5SnapshotWriter> writer;
  const std::size_t n = e.state().size();
  auto write_snapshot = [&] {
    if (!writer) {
      writer = std::make_unique<particles::Hdf5SnapshotWriter>(
          parts / part_name(info.part_count + 1), wopt);
    }
    const particles::Snapshot s = e.snapshot();
    const particles::Contacts k = e.contacts();
    const particles::GasFields g = gas ? gas->fields(e) : particles::GasFields{};
    writer->write(s, &k, g.empty() ? nullptr : &g);
    ++info.snapshots_written;
  };
  auto clock = std::chrono::steady_clock::now();
  std::int64_t clock_step = e.step_count();
  auto rate_now = [&] {
    const auto now = std::chrono::steady_clock::now();
    const double sec = std::chrono::duration<double>(now - clock).count();
    const double r =
        sec > 0 ? static_cast<double>(e.step_count() - clock_step) * static_cast<double>(n) / sec
                : 0.0;
    clock = now;
    clock_step = e.step_count();
    return r;
  };
  auto write_log = [&] {
    write_text_atomically(dir / "log.csv", std::string(kLogHeader) + info.log_rows);
  };
  auto checkpoint = [&] {
    if (writer) {
      writer->commit();
      writer.reset();
      ++info.part_count;
    }
    if (gas) {
      const GasCheckpoint gc = gas->checkpoint(e);
      save_checkpoint(dir / "checkpoint.bin", e, info, &gc);
    } else {
      save_checkpoint(dir / "checkpoint.bin", e, info);
    }
    write_log();
  };
  if (initial_snapshot && gas) {
    // The first exchange before the first step, and the forces at t0 again with the gas in.
    gas->exchange(e);
    e.prime();
  }
  if (initial_snapshot) {
    info.log_rows += log_row(e, 0.0);
    write_snapshot();
    checkpoint();
  }
  Progress progress("simulate steps",
                    static_cast<std::size_t>(total - e.step_count()),
                    Progress::terminal_enabled(opt.quiet));
  const auto t_start = std::chrono::steady_clock::now();
  const std::int64_t first = e.step_count();
  std::int64_t done_here = 0;
  while (e.step_count() < total) {
    const std::int64_t next = e.step_count() + 1;
    const bool snap = next % snap_every == 0 || next == total;
    const bool log = next % log_every == 0 || next == total;
    if (gas && gas->due(e)) gas->exchange(e);
    e.step(snap || log);
    progress.advance();
    if (log) info.log_rows += log_row(e, rate_now());
    if (snap) write_snapshot();
    if (next % ckpt_every == 0 && next < total) checkpoint();
    if (opt.stop_after_steps > 0 && ++done_here >= opt.stop_after_steps) {
      progress.finish();
      RunSummary partial;
      partial.particles = n;
      partial.steps = e.step_count();
      partial.dt = dt;
      return partial;
    }
  }
  progress.finish();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  checkpoint();
  // Merge the parts into particles.h5. Built in memory, a file needs about twice its size
  // (lib/h5); one larger than a quarter of the memory limit (a long run of a large bed: the
  // paper preset's 5 s are ~15 GB) goes straight to disk once the disk is known to hold it (the
  // parts' size: the same data, the same compression). A merge that fails leaves the parts and
  // the last checkpoint, so --resume merges again.
  double part_bytes = 0.0;
  for (std::int64_t k = 1; k <= info.part_count; ++k)
    part_bytes += static_cast<double>(fs::file_size(parts / part_name(k)));
  particles::Hdf5WriteOptions merged = wopt;
  merged.in_memory = part_bytes < 0.25 * static_cast<double>(default_memory_limit_bytes());
  if (!merged.in_memory)
    require_free_space(dir,
                       1.05 * part_bytes + 64.0 * 1024 * 1024,
                       "merging the snapshots into " + (dir / "particles.h5").string(),
                       "they stay in " + parts.string() + "; free some space, then " +
                           opt.names.resume + " " + dir.string());
  std::vector<double> times;
  std::vector<GasXdmf> gas_grids;
  {
    particles::Hdf5SnapshotWriter out(dir / "particles.h5", merged);
    for (std::int64_t k = 1; k <= info.part_count; ++k) {
      particles::Hdf5SnapshotReader in(parts / part_name(k));
      particles::Snapshot s;
      particles::Contacts cts;
      particles::GasFields g;
      while (in.next(s, &cts, &g)) {
        s.source = "fingering simulate, step " + std::to_string(s.step);
        cts.source = s.source;
        if (!g.empty()) {
          GasXdmf x{times.size(), s.time_s, particles::GasFields{}};
          x.grid.cells = g.cells;
          x.grid.origin_m = g.origin_m;
          x.grid.spacing_m = g.spacing_m;
          gas_grids.push_back(std::move(x));
        }
        times.push_back(s.time_s);
        out.write(s, &cts, g.empty() ? nullptr : &g);
      }
    }
    out.commit();
  }
  write_text_atomically(dir / "particles.xdmf", xdmf_text(times, n, gas_grids));
  fs::remove_all(parts);
  RunSummary sum;
  sum.particles = n;
  sum.steps = e.step_count();
  sum.dt = dt;
  sum.snapshots = times.size();
  sum.bytes_per_particle = n > 0 ? static_cast<double>(e.bytes()) / static_cast<double>(n) : 0.0;
  sum.contact_loop = contact_isa_name(e.contact_isa());
  sum.particle_steps_per_s =
      wall > 0 ? static_cast<double>(e.step_count() - first) * static_cast<double>(n) / wall : 0.0;
  sum.wall_s = wall;
  sum.simulated_s = static_cast<double>(e.step_count() - first) * dt;
  if (gas) {
    sum.gas_s = gas->timing().total_s();
    sum.gas_timing = gas->timing();
  }
  return sum;
}

void prepare_dir(const fs::path& dir, bool force, const RunOptions::Names& names) {
  const std::string out = names.out + " " + dir.string();
  if (dir.empty()) throw InputError(names.out + ": an output folder is required");
  if (fs::exists(dir)) {
    if (!force) throw InputError(out + ": exists (pass " + names.force + " to overwrite)");
    if (!fs::is_directory(dir)) throw InputError(out + ": exists and is not a folder");
    for (const char* name :
         {"particles.h5", "particles.xdmf", "log.csv", "checkpoint.bin", "config.toml", ".parts"})
      fs::remove_all(dir / name);
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(out + ": cannot create the folder (" + ec.message() + ")");
  const fs::path probe = dir / ".write_probe";
  std::ofstream f(probe);
  if (!f) throw InputError(out + ": folder is not writable");
  f.close();
  fs::remove(probe);
}

double rayleigh_min(const Config& c, const ParticleState* s) {
  const EngineParams p = engine_params(c, 1.0);
  double t = std::numeric_limits<double>::infinity();
  if (s != nullptr && s->size() > 0) {
    for (std::size_t i = 0; i < s->size(); ++i) {
      const double rho = s->mass[i] / (4.0 / 3.0 * std::numbers::pi * std::pow(s->radius[i], 3));
      t = std::min(t, rayleigh_time(s->radius[i], rho, p.species[s->species[i]].material));
    }
    return t;
  }
  for (const SpeciesConfig* sp : {&c.light, &c.heavy}) {
    if (sp->layer_height_m <= 0) continue;
    t = std::min(t,
                 rayleigh_time(0.5 * sp->diameter_m * (1 - sp->size_spread),
                               sp->density_kg_per_m3,
                               p.species[0].material));
  }
  return t;
}

/// Largest particle diameter of the run (the state's, else the layers' largest size).
double largest_diameter(const Config& c, const ParticleState* s) {
  double d = 0.0;
  if (s != nullptr && s->size() > 0) {
    for (double r : s->radius) d = std::max(d, 2.0 * r);
    return d;
  }
  for (const SpeciesConfig* sp : {&c.light, &c.heavy})
    if (sp->layer_height_m > 0) d = std::max(d, sp->diameter_m * (1 + sp->size_spread));
  return d;
}

double choose_dt(const Config& c, const ParticleState* s, bool force) {
  const double tr = rayleigh_min(c, s);
  if (c.dt_s == 0.0) return c.dt_safety * tr;
  if (c.dt_s > 0.3 * tr && !force) {
    char buf[256];
    std::snprintf(buf,
                  sizeof buf,
                  "dt_s = %g s is above the stability limit 0.3 x Rayleigh time = %g s of the "
                  "smallest particle (pass --force to run anyway, or dt_s = 0 for automatic)",
                  c.dt_s,
                  0.3 * tr);
    throw InputError(buf);
  }
  return c.dt_s;
}

// The bed to pour must fit in memory: estimated in double from the layers (a container of
// 1e300 m would otherwise overflow the count, a 10 km layer pour for days before failing).
// 1 KiB per particle covers the engine's state, lists and buffers (measured: ~650 B).
void require_bed_fits(const Config& c) {
  const ContainerGeometry g = container_geometry(c, false);
  const double n = layer_count_estimate(layer_spec(c, c.light, 0), g) +
                   layer_count_estimate(layer_spec(c, c.heavy, 1), g);
  require_memory_budget(1024.0 * n,
                        default_memory_limit_bytes(),
                        "the poured bed of " + number_text(n) + " particles",
                        "use a smaller container or thinner layers");
}

}  // namespace

EngineParams engine_params(const Config& c, double dt) {
  EngineParams p;
  p.container = container_geometry(c, true);
  Material m{c.contact_youngs_modulus_pa, c.contact_poisson_ratio};
  p.species = {SpeciesInfo{c.light.type, c.light.density_kg_per_m3, m},
               SpeciesInfo{c.heavy.type, c.heavy.density_kg_per_m3, m}};
  p.wall_material = Material{c.wall_youngs_modulus_pa, c.wall_poisson_ratio};
  p.restitution = c.contact_restitution;
  p.friction = c.contact_friction;
  p.rolling_friction = c.contact_rolling_friction;
  p.wall_restitution = c.wall_restitution;
  p.wall_friction = c.wall_friction;
  p.wall_rolling_friction = c.wall_rolling_friction;
  p.gravity = c.gravity_m_per_s2;
  p.dt = dt;
  p.skin = c.skin_m;
  p.threads = static_cast<int>(c.threads);
  return p;
}

double stable_dt_limit(const Config& c, const ParticleState& s) {
  return 0.3 * rayleigh_min(c, &s);
}

namespace {

/// The settling phases' engine parameters: the container at rest.
EngineParams settling_params(const Config& c, double dt) {
  EngineParams still = engine_params(c, dt);
  still.container = container_geometry(c, false);
  return still;
}

/// Writes a checkpoint of a settling phase (nullptr: none wanted).
using SettleCheckpoint = std::function<void(const Engine&, RunPhase, const std::mt19937_64&)>;

/// Pours and settles the layers, from layer `first` on (0 light, 1 heavy). `e`: null to pour
/// layer `first`, or its engine part-way through settling (a resumed checkpoint), whose step
/// count is the number of settling steps done. `rng`: the pour's generator as it stands after
/// the pours so far. Checkpoints (if `save`) every checkpoint_interval_s of settling, and right
/// after each pour. Returns the engine at t = 0 with the vibrating container, ready to step.
Engine pour_and_settle(const Config& c,
                       double dt,
                       bool quiet,
                       std::mt19937_64& rng,
                       std::uint8_t first,
                       std::unique_ptr<Engine> e,
                       const SettleCheckpoint& save) {
  const EngineParams still = settling_params(c, dt);
  const std::int64_t settle = std::llround(c.insertion_settle_time_s / dt);
  const std::int64_t ckpt_every = every(c.checkpoint_interval_s, dt);
  const SpeciesConfig* layers[2] = {&c.light, &c.heavy};
  for (std::uint8_t sp = first; sp < 2; ++sp) {
    const SpeciesConfig& cfg = *layers[sp];
    if (cfg.layer_height_m <= 0.0) continue;
    const RunPhase phase = sp == 0 ? RunPhase::kSettlingLight : RunPhase::kSettlingHeavy;
    if (sp != first || !e) {  // pour this layer on what has settled so far
      const LayerSpec spec = layer_spec(c, cfg, sp);
      double z_start = c.container_z0_m;
      ParticleState s;
      if (e) {
        s = e->state();
        for (std::size_t i = 0; i < s.size(); ++i)
          z_start = std::max(z_start, s.z[i] + s.radius[i]);
      }
      pour_layer(s, spec, still.container, z_start, rng);
      e = std::make_unique<Engine>(still, s);
      e->prime();
      if (save) save(*e, phase, rng);
    }
    Progress progress(sp == 0 ? "settling light layer" : "settling heavy layer",
                      static_cast<std::size_t>(settle),
                      Progress::terminal_enabled(quiet));
    progress.advance(static_cast<std::size_t>(std::min(e->step_count(), settle)));
    while (e->step_count() < settle) {
      e->step(false);
      progress.advance();
      if (save && e->step_count() % ckpt_every == 0 && e->step_count() < settle)
        save(*e, phase, rng);
    }
    progress.finish();
  }
  if (!e)
    throw InputError("light.layer_height_m, heavy.layer_height_m: both are 0, nothing to simulate");
  e->set_container(container_geometry(c, true));
  e->set_step(0);
  e->prime();
  return std::move(*e);
}

std::string rng_text(const std::mt19937_64& rng) {
  std::ostringstream o;
  o.imbue(std::locale::classic());  // plain digits whatever the global locale
  o << rng;
  return o.str();
}

/// Settling checkpoints into `path`: the run's header (`base`: config hash, dt) with the phase
/// and the pour's generator.
SettleCheckpoint settling_checkpoints(const fs::path& path, const CheckpointInfo& base) {
  return [path, base](const Engine& e, RunPhase phase, const std::mt19937_64& rng) {
    CheckpointInfo info = base;
    info.phase = phase;
    info.rng_state = rng_text(rng);
    save_checkpoint(path, e, info);
  };
}

}  // namespace

Engine prepare_poured(const Config& c, double dt, bool quiet) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(c.seed));
  return pour_and_settle(c, dt, quiet, rng, 0, nullptr, nullptr);
}

ParticleState read_initial(const fs::path& path, Config& c, std::int64_t index) {
  particles::Snapshot snap;
  const particles::ParticleFormat f = particles::detect_format(path);
  // index >= 0 counts from the first snapshot, < 0 from the last (-1: the last).
  auto resolve = [&](std::size_t count) {
    const std::int64_t n = static_cast<std::int64_t>(count);
    const std::int64_t k = index < 0 ? n + index : index;
    if (n == 0) throw InputError(path.string() + ": no snapshots");
    if (k < 0 || k >= n)
      throw InputError(path.string() + ": snapshot " + std::to_string(index) +
                       " requested, the file has " + std::to_string(n) + " (0 to " +
                       std::to_string(n - 1) + ", or -1 to -" + std::to_string(n) + ")");
    return static_cast<std::size_t>(k);
  };
  if (f == particles::ParticleFormat::kHdf5) {
    particles::Hdf5SnapshotReader in(path);
    snap = in.read(resolve(in.size()));
  } else if (f == particles::ParticleFormat::kDumpCustom) {
    std::size_t k = 0;
    if (index != 0) {  // count the frames first (a dump custom has no index)
      particles::DumpCustomReader counter(path);
      while (counter.next(snap)) {
      }
      k = resolve(counter.count());
    }
    particles::DumpCustomReader in(path);
    for (std::size_t q = 0; q <= k; ++q)
      if (!in.next(snap)) throw InputError(path.string() + ": no snapshots");
  } else {
    throw InputError(path.string() +
                     ": a dump local holds contacts, not particles (expected a dump custom or HDF5 "
                     "snapshot file)");
  }
  const std::string w = snap.source.empty() ? path.string() : snap.source;
  if (!snap.has_type()) throw InputError(w + ": the particles have no type column");
  if (!snap.has_radius()) throw InputError(w + ": the particles have no radius or diameter column");
  if (!snap.has_mass() && !snap.has_density())
    throw InputError(w + ": the particles have neither mass nor density");
  auto set_if_free = [&](const char* key, double& field, double value) {
    if (!c.explicitly_set.count(key)) field = value;
  };
  set_if_free("container.x0_m", c.container_x0_m, snap.box.lo.x());
  set_if_free("container.y0_m", c.container_y0_m, snap.box.lo.y());
  set_if_free("container.z0_m", c.container_z0_m, snap.box.lo.z());
  set_if_free("container.width_m", c.container_width_m, snap.box.hi.x() - snap.box.lo.x());
  set_if_free("container.depth_m", c.container_depth_m, snap.box.hi.y() - snap.box.lo.y());
  set_if_free("container.height_m", c.container_height_m, snap.box.hi.z() - snap.box.lo.z());
  if (!c.explicitly_set.count("container.periodic_x"))
    c.container_periodic_x = snap.box.periodic[0];
  if (!(c.container_width_m > 0) || !(c.container_depth_m > 0) || !(c.container_height_m > 0))
    throw InputError(w + ": the box is empty; set container.width_m, depth_m and height_m");
  ParticleState s;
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
    const bool inside =
        p.x() >= c.container_x0_m - (c.container_periodic_x ? 1e300 : 0.0) &&
        p.x() <= c.container_x0_m + c.container_width_m + (c.container_periodic_x ? 1e300 : 0.0) &&
        p.y() >= c.container_y0_m && p.y() <= c.container_y0_m + c.container_depth_m &&
        p.z() >= c.container_z0_m &&
        (!c.container_lid || p.z() <= c.container_z0_m + c.container_height_m);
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
  return s;
}

RunSummary run_fresh(Config c, const RunOptions& opt) {
  validate(c);
  std::optional<ParticleState> initial;
  if (opt.initial) {
    initial = read_initial(*opt.initial, c, opt.initial_snapshot);
  } else {
    require_bed_fits(c);
  }
  const double dt = choose_dt(c, initial ? &*initial : nullptr, opt.force);
  if (c.gas_enabled) validate_gas(c, dt, largest_diameter(c, initial ? &*initial : nullptr));
  prepare_dir(opt.out_dir, opt.force, opt.names);
  const std::string cfg_text = to_toml(c);
  write_text_atomically(opt.out_dir / "config.toml", cfg_text);
  CheckpointInfo info;
  info.config_hash = fnv1a64(cfg_text.data(), cfg_text.size());
  info.dt = dt;
  if (initial) {
    Engine e(engine_params(c, dt), std::move(*initial));
    e.prime();
    const auto [worst, where] = worst_overlap(e);
    if (worst > c.insertion_max_overlap_fraction) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.3g", worst);
      throw InputError(opt.initial->string() + ": " + where + " overlap by " + buf +
                       " of the smaller radius (more than insertion.max_overlap_fraction = " +
                       std::to_string(c.insertion_max_overlap_fraction) + ")");
    }
    std::unique_ptr<GasCoupling> gas;
    if (c.gas_enabled) gas = std::make_unique<GasCoupling>(c, dt);
    return drive(e, c, opt.out_dir, info, opt, true, gas.get());
  }
  std::mt19937_64 rng(static_cast<std::uint64_t>(c.seed));
  Engine e = pour_and_settle(c,
                             dt,
                             opt.quiet,
                             rng,
                             0,
                             nullptr,
                             settling_checkpoints(opt.out_dir / "checkpoint.bin", info));
  std::unique_ptr<GasCoupling> gas;
  if (c.gas_enabled) gas = std::make_unique<GasCoupling>(c, dt);
  return drive(e, c, opt.out_dir, info, opt, true, gas.get());
}

RunSummary run_resume(const fs::path& dir,
                      const std::optional<Config>& check,
                      const RunOptions& opt) {
  const fs::path cfg_path = dir / "config.toml";
  if (!fs::exists(cfg_path))
    throw InputError(opt.names.resume + " " + dir.string() +
                     ": no config.toml (not a simulate run folder)");
  if (fs::exists(dir / "particles.h5"))
    throw InputError(opt.names.resume + " " + dir.string() +
                     ": the run is already complete (particles.h5 exists)");
  Config c;
  load_toml_file(c, cfg_path);
  if (check) {
    std::istringstream a(describe(*check)), b(describe(c));
    std::string la, lb;
    while (std::getline(a, la) && std::getline(b, lb)) {
      if (la != lb) {
        throw InputError(opt.names.resume + " " + dir.string() +
                         ": the given config differs from " + cfg_path.string() + " (" +
                         la.substr(0, la.find("  #")) + " vs " + lb.substr(0, lb.find("  #")) +
                         ")");
      }
    }
  }
  const fs::path ck = dir / "checkpoint.bin";
  if (!fs::exists(ck))
    throw InputError(opt.names.resume + " " + dir.string() + ": no checkpoint.bin to resume from");
  const CheckpointInfo head = peek_checkpoint(ck, nullptr);
  if (head.config_hash != config_hash(c))
    throw InputError(ck.string() + ": made with another config than " + cfg_path.string());
  if (head.phase != RunPhase::kVibrating) {
    // Killed while the initial state was settling: continue the settling from the checkpoint
    // (the same steps, and the heavy layer's pour from the same generator state), then run.
    auto settling = std::make_unique<Engine>(settling_params(c, head.dt), ParticleState{});
    const CheckpointInfo stored = load_checkpoint(ck, *settling);
    std::mt19937_64 rng;
    std::istringstream rng_in(stored.rng_state);
    rng_in.imbue(std::locale::classic());
    rng_in >> rng;
    if (!rng_in) throw InputError(ck.string() + ": checkpoint's random state is unreadable");
    fs::remove_all(dir / ".parts");  // none is written before the vibrated run
    CheckpointInfo info;
    info.config_hash = stored.config_hash;
    info.dt = stored.dt;
    Engine e = pour_and_settle(c,
                               head.dt,
                               opt.quiet,
                               rng,
                               stored.phase == RunPhase::kSettlingHeavy ? 1 : 0,
                               std::move(settling),
                               settling_checkpoints(ck, info));
    std::unique_ptr<GasCoupling> gas;
    if (c.gas_enabled) gas = std::make_unique<GasCoupling>(c, head.dt);
    return drive(e, c, dir, info, opt, true, gas.get());
  }
  Engine e(engine_params(c, head.dt), ParticleState{});
  std::unique_ptr<GasCoupling> gas;
  CheckpointInfo info;
  if (c.gas_enabled) {
    gas = std::make_unique<GasCoupling>(c, head.dt);
    GasCheckpoint gc;
    info = load_checkpoint(ck, e, &gc);
    gas->restore(gc, e);
  } else {
    info = load_checkpoint(ck, e);
  }
  // Parts committed after the checkpoint belong to steps that will be run again.
  const fs::path parts = dir / ".parts";
  if (fs::exists(parts)) {
    for (const auto& entry : fs::directory_iterator(parts)) {
      const std::string name = entry.path().filename().string();
      long long k = 0;
      if (std::sscanf(name.c_str(), "part_%lld.h5", &k) == 1 && k <= info.part_count &&
          name == part_name(k))
        continue;
      fs::remove_all(entry.path());
    }
  }
  for (std::int64_t k = 1; k <= info.part_count; ++k)
    if (!fs::exists(parts / part_name(k)))
      throw InputError(opt.names.resume + " " + dir.string() + ": snapshot part " + part_name(k) +
                       " is missing");
  return drive(e, c, dir, info, opt, false, gas.get());
}

}  // namespace fingering::dem

namespace fingering::dem {

double checked_poured_dt(const Config& c, bool force) {
  validate(c);
  require_bed_fits(c);
  const double dt = choose_dt(c, nullptr, force);
  if (c.gas_enabled) validate_gas(c, dt, largest_diameter(c, nullptr));
  return dt;
}

}  // namespace fingering::dem
