#include "fingering/simulate/run.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <locale>
#include <memory>
#include <random>
#include <sstream>

#include "fingering/core/atomic_file.hpp"
#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/folder_lock.hpp"
#include "fingering/core/progress.hpp"
#include "fingering/particles/snapshot_sink.hpp"
#include "fingering/simulate/checkpoint.hpp"
#include "fingering/simulate/driver.hpp"
#include "fingering/simulate/initial.hpp"
#include "fingering/simulate/setup.hpp"
#include "run_hooks.hpp"

namespace fingering::simulate {
namespace fs = std::filesystem;
using dem::Engine;
using dem::ParticleState;
namespace {

std::uint64_t config_hash(const Config& c) {
  const std::string t = to_toml(c);
  return fnv1a64(t.data(), t.size());
}

/// The keys a run that blew up likely owes it to, with their values (for BlowUpHook's line).
std::string blow_up_suspects(const Config& c, double dt) {
  char buf[512];
  std::snprintf(buf,
                sizeof buf,
                "likely keys: dt_s (%g s here) against contact.youngs_modulus_pa = %g and "
                "wall.youngs_modulus_pa = %g, gravity_m_per_s2 = %g, vibration.amplitude_m = %g "
                "at vibration.frequency_hz = %g",
                dt,
                c.contact.youngs_modulus_pa,
                c.wall.youngs_modulus_pa,
                c.engine.gravity_m_per_s2,
                c.container.amplitude,
                c.container.frequency);
  std::string s = buf;
  if (c.gas.enabled) {
    std::snprintf(buf,
                  sizeof buf,
                  ", gas.inlet_velocity_m_per_s = %g, gas.density_kg_per_m3 = %g, "
                  "gas.viscosity_pa_s = %g",
                  c.gas.inlet_velocity_m_per_s,
                  c.gas.density_kg_per_m3,
                  c.gas.viscosity_pa_s);
    s += buf;
  }
  return s;
}

/// Steps the engine to the end of the run (the driver, with the gas, log, snapshot and
/// checkpoint hooks), then merges the snapshots. `fresh`: the run begins at the engine's state
/// (the hooks' start: the first exchange, log row, snapshot and checkpoint); else it resumes.
RunSummary drive(Engine& e,
                 const Config& c,
                 const fs::path& dir,
                 CheckpointInfo info,
                 const RunOptions& opt,
                 bool fresh,
                 GasCoupling* gas) {
  const double dt = info.dt;
  const std::int64_t total = step_count(c.run.duration_s, dt, "duration_s");
  particles::Hdf5WriteOptions wopt;
  wopt.compression_level = static_cast<int>(c.output.compression_level);
  wopt.creator = "fingering simulate";
  particles::Hdf5RunSink sink(dir, wopt, info.part_count);
  if (!fresh) sink.drop_uncommitted(opt.names.resume + " " + dir.string());
  const std::size_t n = e.state().size();

  Driver driver;
  BlowUpHook blow_up(std::min({steps_per(c.run.log_interval_s, dt, "log_interval_s"),
                               steps_per(c.run.snapshot_interval_s, dt, "snapshot_interval_s"),
                               gas ? gas->interval_steps() : std::int64_t{1} << 62}),
                     blow_up_suspects(c, dt));
  driver.add(blow_up);
  if (gas) driver.add(*gas);
  LogHook log(info, steps_per(c.run.log_interval_s, dt, "log_interval_s"), total, e);
  driver.add(log);
  SnapshotHook snapshots(
      info,
      sink,
      steps_per(c.run.snapshot_interval_s, dt, "snapshot_interval_s"),
      total,
      gas ? SnapshotHook::GasFieldsOf([gas](const Engine& en) { return gas->fields(en); })
          : SnapshotHook::GasFieldsOf());
  driver.add(snapshots);
  CheckpointHook checkpoints(info,
                             sink,
                             log,
                             gas,
                             dir,
                             steps_per(c.run.checkpoint_interval_s, dt, "checkpoint_interval_s"),
                             total);
  driver.add(checkpoints);
  if (fresh) driver.start(e);
  Progress progress("simulate steps",
                    static_cast<std::size_t>(total - e.step_count()),
                    Progress::resolve(opt.progress, opt.quiet));
  ProgressHook bar(progress);
  driver.add(bar);
  StopAfterHook stop(opt.stop_after_steps);
  driver.add(stop);

  const auto t_start = std::chrono::steady_clock::now();
  const std::int64_t first = e.step_count();
  const bool complete = driver.run(e, total);
  progress.finish();
  if (!complete) {
    RunSummary partial;
    partial.particles = n;
    partial.steps = e.step_count();
    partial.dt = dt;
    return partial;
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  checkpoints.save(e);
  RunSummary sum;
  sum.snapshots = sink.finish(opt.names.resume + " " + dir.string());
  if (opt.stop_before_marker) return sum;
  // Written last but for the parts' removal: until it exists, --resume finishes the run again
  // from its final checkpoint and parts (a stop during the merge or before the XDMF file).
  write_text_atomically(dir / kCompleteMarker,
                        "complete: " + std::to_string(sum.snapshots) + " snapshots, " +
                            std::to_string(e.step_count()) + " steps\n");
  sink.remove_parts();
  sum.particles = n;
  sum.steps = e.step_count();
  sum.dt = dt;
  sum.bytes_per_particle = n > 0 ? static_cast<double>(e.bytes()) / static_cast<double>(n) : 0.0;
  sum.contact_loop = dem::contact_isa_name(e.contact_isa());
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

/// A checkpoint's dt must be the one the config gives (dt_s, or for dt_s = 0 the Rayleigh
/// time's share: of the poured layers, or of the particles themselves for an --initial run;
/// `restored` is null before the particles are read). A crafted one would run the same
/// simulated time in another number of steps, or none.
bool dt_matches(const Config& c, double dt, const ParticleState* restored) {
  if (c.run.dt_s > 0.0) return dt == c.run.dt_s;
  return dt == choose_dt(c, nullptr, true, "") ||
         (restored != nullptr && dt == choose_dt(c, restored, true, ""));
}

/// The step a restored checkpoint stands at lies within its phase (the vibrated run's
/// `duration_s`, or the settling's).
void require_step_within(const fs::path& ck, std::int64_t step, std::int64_t last) {
  if (step < 0 || step > last)
    throw InputError(ck.string() + ": checkpoint's step " + std::to_string(step) +
                     " lies outside the run (0 to " + std::to_string(last) + ")");
}

/// Removes what a process killed while writing into `dir` left: the hidden temporary files of
/// AtomicOutput (".NAME.tmp-..."), which a SIGKILL gives no chance to clean up. Only while
/// holding the folder's lock (no other run writes there).
void remove_stale_temp_files(const fs::path& dir) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp-") != std::string::npos)
      fs::remove_all(entry.path(), ec);
  }
}

/// Makes (or, with `force`, empties) the run folder and locks it for this run.
FolderLock prepare_dir(const fs::path& dir, bool force, const RunOptions::Names& names) {
  const std::string out = names.out + " " + dir.string();
  if (dir.empty()) throw InputError(names.out + ": an output folder is required");
  const bool existed = fs::exists(dir);
  if (existed) {
    if (!force) throw InputError(out + ": exists (pass " + names.force + " to overwrite)");
    if (!fs::is_directory(dir)) throw InputError(out + ": exists and is not a folder");
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(out + ": cannot create the folder (" + ec.message() + ")");
  FolderLock lock(dir, out);  // before anything of a run writing there is removed
  if (existed) {
    // Not config.toml: it is replaced atomically once the run's is written, and a stop in
    // between (a sweep's run started afresh) left a folder that --resume could not read.
    for (const char* name :
         {"particles.h5", "particles.xdmf", "log.csv", "checkpoint.bin", ".parts", kCompleteMarker})
      fs::remove_all(dir / name);
    remove_stale_temp_files(dir);
  }
  const fs::path probe = dir / ".write_probe";
  std::ofstream f(probe);
  if (!f) throw InputError(out + ": folder is not writable");
  f.close();
  fs::remove(probe);
  return lock;
}

}  // namespace

void tidy_complete_run(const fs::path& dir) {
  std::error_code ec;
  fs::remove_all(dir / ".parts", ec);  // a stop after the marker, before they were removed
  remove_stale_temp_files(dir);
}

bool run_is_complete(const fs::path& dir) {
  // Run folders made before the marker: complete once the merge removed the parts.
  return fs::exists(dir / kCompleteMarker) ||
         (fs::exists(dir / "particles.h5") && fs::exists(dir / "particles.xdmf") &&
          !fs::exists(dir / ".parts"));
}

CheckedRun check_fresh_run(Config c, const RunOptions& opt) {
  validate(c);
  CheckedRun out;
  std::optional<ParticleState> initial;
  if (opt.initial) {
    InitialState read = read_initial(*opt.initial, c, opt.initial_snapshot);
    read.box.apply(c);
    initial = std::move(read.particles);
  } else {
    require_bed_fits(c);
    require_lists_fit(c, nullptr);
  }
  const ParticleState* particles = initial ? &*initial : nullptr;
  out.dt = choose_dt(c, particles, opt.unstable_dt, opt.names.unstable_dt);
  if (c.gas.enabled) validate_gas(c, out.dt, largest_diameter(c, particles));
  check_step_counts(c, out.dt);
  if (initial)
    out.initial = checked_initial_engine(c, std::move(*initial), out.dt, opt.initial->string());
  out.config = std::move(c);
  return out;
}

RunSummary run_fresh(Config config, const RunOptions& opt) {
  // Every check before the folder is made: nothing is written for a config or --initial file
  // that a run refuses (issue 23 #3).
  CheckedRun checked = check_fresh_run(std::move(config), opt);
  const Config& c = checked.config;
  const double dt = checked.dt;
  const FolderLock lock = prepare_dir(opt.out_dir, opt.force, opt.names);
  const std::string cfg_text = to_toml(c);
  write_text_atomically(opt.out_dir / "config.toml", cfg_text);
  CheckpointInfo info;
  info.config_hash = fnv1a64(cfg_text.data(), cfg_text.size());
  info.dt = dt;
  std::unique_ptr<Engine> e = std::move(checked.initial);
  if (!e) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(c.run.seed));
    e = std::make_unique<Engine>(
        pour_and_settle(c,
                        dt,
                        Progress::resolve(opt.progress, opt.quiet),
                        rng,
                        0,
                        nullptr,
                        settling_checkpoints(opt.out_dir / "checkpoint.bin", info)));
  }
  std::unique_ptr<GasCoupling> gas;
  if (c.gas.enabled) gas = std::make_unique<GasCoupling>(c, dt);
  return drive(*e, c, opt.out_dir, info, opt, true, gas.get());
}

RunSummary run_resume(const fs::path& dir,
                      const std::optional<Config>& check,
                      const RunOptions& opt) {
  const fs::path cfg_path = dir / "config.toml";
  if (!fs::exists(cfg_path)) {
    // A sweep stopped while its folders were made has them but not yet its list (sweep.txt,
    // written last): it cannot be resumed, only started again.
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (fs::exists(entry.path() / "config.toml"))
        throw InputError(opt.names.resume + " " + dir.string() +
                         ": a sweep stopped before its list (sweep.txt) was written; start the "
                         "sweep again (with " +
                         opt.names.force + ")");
    throw InputError(opt.names.resume + " " + dir.string() +
                     ": no config.toml (not a simulate run folder)");
  }
  const FolderLock lock(dir, opt.names.resume + " " + dir.string());
  remove_stale_temp_files(dir);
  if (run_is_complete(dir)) {
    tidy_complete_run(dir);
    throw InputError(opt.names.resume + " " + dir.string() + ": the run is already complete");
  }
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
    // Stopped before its first checkpoint: its config.toml alone does not say whether it
    // started from --initial particles, so it cannot be restarted from here; say what to run.
    throw InputError(opt.names.resume + " " + dir.string() +
                     ": no checkpoint.bin to resume from (the run stopped before its first "
                     "checkpoint; run it again with " +
                     opt.names.force + ")");
  const CheckpointInfo head = peek_checkpoint(ck, nullptr);
  if (head.config_hash != config_hash(c))
    throw InputError(ck.string() + ": made with another config than " + cfg_path.string());
  const auto dt_error = [&] {
    char text[32];  // the shortest text that reads back as the same double
    *std::to_chars(text, text + sizeof text - 1, head.dt).ptr = '\0';
    return InputError(ck.string() + ": checkpoint's time step " + text + " s is not the one " +
                      cfg_path.string() + " gives");
  };
  // For dt_s = 0 a vibrated run's dt may come from its --initial particles: checked once read.
  if ((c.run.dt_s > 0.0 || head.phase != RunPhase::kVibrating) && !dt_matches(c, head.dt, nullptr))
    throw dt_error();
  if (head.phase != RunPhase::kVibrating) {
    // Killed while the initial state was settling: continue the settling from the checkpoint
    // (the same steps, and the heavy layer's pour from the same generator state), then run.
    auto settling = std::make_unique<Engine>(settling_params(c, head.dt), ParticleState{});
    const CheckpointInfo stored = load_checkpoint(ck, *settling);
    require_step_within(ck,
                        settling->step_count(),
                        step_count(c.insertion.settle_time_s, head.dt, "insertion.settle_time_s"));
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
                               Progress::resolve(opt.progress, opt.quiet),
                               rng,
                               stored.phase == RunPhase::kSettlingHeavy ? 1 : 0,
                               std::move(settling),
                               settling_checkpoints(ck, info));
    std::unique_ptr<GasCoupling> gas;
    if (c.gas.enabled) gas = std::make_unique<GasCoupling>(c, head.dt);
    return drive(e, c, dir, info, opt, true, gas.get());
  }
  Engine e(engine_params(c, head.dt), ParticleState{});
  std::unique_ptr<GasCoupling> gas;
  if (c.gas.enabled) gas = std::make_unique<GasCoupling>(c, head.dt);
  // Parts committed after the checkpoint belong to steps that will be run again (drive).
  const CheckpointInfo info = load_checkpoint(ck, e, gas.get());
  if (!dt_matches(c, head.dt, &e.state())) throw dt_error();
  require_step_within(ck, e.step_count(), step_count(c.run.duration_s, head.dt, "duration_s"));
  // At most one snapshot per interval since step 0 (and the last step's): a crafted count of
  // 2^62 went through with exit 0 (found by scripts/reliability_generator.py).
  const std::int64_t every = steps_per(c.run.snapshot_interval_s, head.dt, "snapshot_interval_s");
  if (info.snapshots_written > e.step_count() / every + 2)
    throw InputError(ck.string() + ": checkpoint's snapshot counts are inconsistent (" +
                     std::to_string(info.snapshots_written) + " snapshots by step " +
                     std::to_string(e.step_count()) + ")");
  return drive(e, c, dir, info, opt, false, gas.get());
}

}  // namespace fingering::simulate
