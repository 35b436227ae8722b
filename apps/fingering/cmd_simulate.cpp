// fingering simulate: the toolkit's DEM engine (lib/dem driven by lib/simulate, docs/generator.md)
// on the paper's shaken binary bed. Writes a run folder that `fingering dumps` reads as it is.
//
//   fingering simulate --preset small --out runs/small
//   fingering simulate --config run.toml --set contact.friction=0.1 --out runs/mu01
//   fingering simulate --initial settled.txt --set duration_s=0.02 --out runs/x
//   fingering simulate --resume runs/small
//   fingering simulate --preset paper --export-liggghts decks/paper
//   fingering simulate --print-config --preset paper
//   fingering simulate --sweep contact.friction=0,0.1,0.3 --out runs/mu   # runs/mu/<key>=<v>/
//   fingering simulate --resume runs/mu                                  # its unfinished runs
//
// Steps: 1. the config: preset, then --config, then each --set (later wins), checked;
// 2. one action: print, export, resume, a sweep or a fresh run.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "choice_flags.hpp"
#include "commands.hpp"
#include "fingering/core/atomic_file.hpp"
#include "fingering/core/error.hpp"
#include "fingering/simulate/config.hpp"
#include "fingering/simulate/liggghts_export.hpp"
#include "fingering/simulate/run.hpp"
#include "fingering/simulate/sweep.hpp"

namespace fingering::app {
namespace {

struct SimulateFlags {
  std::string preset;
  std::filesystem::path config;
  std::vector<std::string> sets;
  std::filesystem::path out;
  std::filesystem::path initial;
  std::int64_t initial_snapshot = 0;
  std::filesystem::path resume;
  std::filesystem::path export_dir;
  std::string sweep;
  bool print_config = false;
  bool force = false;
  bool unstable_dt = false;
  bool quiet = false;
  ProgressMode progress = ProgressMode::kAuto;  // --progress
};

simulate::Config build_config(const SimulateFlags& f) {
  simulate::Config c = simulate::preset_config(f.preset.empty() ? "small" : f.preset, "--preset");
  if (!f.config.empty()) simulate::load_toml_file(c, f.config);
  for (const std::string& s : f.sets) simulate::apply_set(c, s, "--set");
  simulate::validate(c);
  return c;
}

// What Ctrl-C (or a batch system's SIGTERM) prints: the checkpoints are kept, the run continues
// with --resume (issue 22: no silent exit).
void note_interrupt(const std::filesystem::path& dir, bool sweep) {
  set_interrupt_note(
      (sweep ? "the sweep in " + dir.string() +
                   " stopped; kept: its finished runs and the "
                   "checkpoints of the one in progress"
             : "the run in " + dir.string() +
                   " stopped; kept: the checkpoints written so far (none yet before the first "
                   "checkpoint_interval_s: then start again with --force)") +
      "; continue with: fingering simulate --resume " + dir.string());
}

// The account's last line: every file of the run folder (docs/generator.md, "Output folder"),
// the ones there at the end, each as a path.
void print_run_files(const std::filesystem::path& dir) {
  std::string list;
  for (const char* name :
       {"config.toml", "particles.h5", "particles.xdmf", "log.csv", "checkpoint.bin"}) {
    std::error_code ec;
    if (!std::filesystem::exists(dir / name, ec)) continue;
    list += (list.empty() ? "" : ", ") + (dir / name).string();
  }
  if (!list.empty()) std::fprintf(stderr, "simulate: wrote %s\n", list.c_str());
}

int finish_sweep(const std::filesystem::path& dir, const simulate::RunOptions& opt) {
  note_interrupt(dir, true);
  const simulate::SweepSummary s = simulate::run_sweep(dir, opt, "--sweep");
  if (!opt.quiet)
    std::fprintf(stderr,
                 "simulate: sweep of %s over %zu values complete in %s (%zu were already)\n",
                 s.key.c_str(),
                 s.values,
                 dir.c_str(),
                 s.already_complete);
  return 0;
}

// --sweep key=v1,v2,...: one run folder per value (lib/simulate sweep.hpp), then its runs.
int run_sweep(const SimulateFlags& f, const simulate::RunOptions& opt) {
  if (!f.initial.empty() || !f.export_dir.empty() || f.print_config || !f.resume.empty())
    throw InputError(
        "--sweep: takes no --initial, --export-liggghts, --print-config or --resume (resume a "
        "sweep with --resume DIR alone)");
  if (f.out.empty()) throw InputError("--sweep: needs --out DIR (one run folder per value)");
  simulate::prepare_sweep(
      build_config(f), simulate::parse_sweep(f.sweep, "--sweep"), f.out, opt, "--sweep");
  return finish_sweep(f.out, opt);
}

int run_simulate(const SimulateFlags& f) {
  if (f.initial_snapshot != 0 && f.initial.empty())
    throw InputError("--initial-snapshot: needs --initial FILE");
  simulate::RunOptions opt;
  opt.force = f.force;
  opt.unstable_dt = f.unstable_dt;
  opt.quiet = f.quiet;
  opt.progress = f.progress;
  opt.names = {
      .out = "--out", .resume = "--resume", .force = "--force", .unstable_dt = "--unstable-dt"};
  if (!f.sweep.empty()) return run_sweep(f, opt);
  if (!f.resume.empty()) {
    if (!f.out.empty() || !f.initial.empty() || !f.export_dir.empty() || f.print_config)
      throw InputError("--resume: takes no --out, --initial, --export-liggghts or --print-config");
    if (std::filesystem::exists(f.resume / "sweep.txt")) {
      if (!f.preset.empty() || !f.config.empty() || !f.sets.empty())
        throw InputError("--resume " + f.resume.string() +
                         ": a sweep resumes from its own configs");
      return finish_sweep(f.resume, opt);
    }
    std::optional<simulate::Config> check;
    if (f.preset.empty() && f.config.empty() && !f.sets.empty() &&
        std::filesystem::exists(f.resume / "config.toml")) {
      // --set alone states values of the run's own config (issue 23 #13: built on the small
      // preset, `--set seed=<its seed>` was refused for its duration_s).
      simulate::Config c;
      simulate::load_toml_file(c, f.resume / "config.toml");
      for (const std::string& s : f.sets) simulate::apply_set(c, s, "--set");
      simulate::validate(c);
      check = c;
    } else if (!f.preset.empty() || !f.config.empty() || !f.sets.empty()) {
      check = build_config(f);
    }
    note_interrupt(f.resume, false);
    const simulate::RunSummary s = simulate::run_resume(f.resume, check, opt);
    if (!f.quiet)
      std::fprintf(stderr,
                   "simulate: resumed %s to step %lld (%zu particles, contact loop %s)\n",
                   f.resume.c_str(),
                   static_cast<long long>(s.steps),
                   s.particles,
                   s.contact_loop.c_str());
    if (!f.quiet) print_run_files(f.resume);
    return 0;
  }
  simulate::Config c = build_config(f);
  if (!f.initial.empty()) opt.initial = f.initial;
  opt.initial_snapshot = f.initial_snapshot;
  if (f.print_config) {
    // The checks of a run (time step, gas, memory, step counts; an --initial file's particles
    // and overlaps), nothing made: what the docs recommend --print-config for (issue 23 #12).
    (void)simulate::check_fresh_run(c, opt);
    std::fputs(simulate::to_flat_toml(c).c_str(), stdout);
    return 0;
  }
  if (!f.export_dir.empty()) {
    // The checks a run makes (the bed's memory among them: a box of 1 km was exported for
    // LIGGGHTS to pour 7e7 grains into), so that a deck is written only for a config that runs.
    (void)simulate::check_fresh_run(c, opt);
    simulate::export_liggghts(c,
                              f.export_dir,
                              f.initial.empty() ? std::nullopt : std::optional(f.initial),
                              f.force,
                              f.initial_snapshot,
                              "--export-liggghts",
                              "--force",
                              f.unstable_dt,
                              "--unstable-dt");
    if (!f.quiet)
      std::fprintf(stderr, "simulate: LIGGGHTS deck written to %s\n", f.export_dir.c_str());
    if (c.gas.enabled)  // said even with --quiet: the deck is not the run the config describes
      std::fprintf(stderr,
                   "fingering: warning: the gas (gas.enabled = true) is not in the deck: LIGGGHTS "
                   "alone runs the DEM only\n");
    if (f.out.empty()) return 0;
  }
  if (f.out.empty())
    throw InputError(
        "--out: an output folder is required (or --print-config, --export-liggghts, --resume)");
  opt.out_dir = f.out;
  note_interrupt(f.out, false);
  const simulate::RunSummary s = simulate::run_fresh(c, opt);
  if (!f.quiet)
    std::fprintf(
        stderr,
        "simulate: %zu particles, %lld steps of %.3g s, %zu snapshots, %.3g particle-steps/s, "
        "%.0f B/particle, contact loop %s -> %s\n",
        s.particles,
        static_cast<long long>(s.steps),
        s.dt,
        s.snapshots,
        s.particle_steps_per_s,
        s.bytes_per_particle,
        s.contact_loop.c_str(),
        f.out.c_str());
  if (!f.quiet && s.gas_timing.exchanges > 0)
    std::fprintf(stderr,
                 "simulate: gas and coupling %.3g s of %.3g s (%.1f %%: void fraction %.3g s, gas "
                 "%.3g s, exchange %.3g s, %lld exchanges); %.3g simulated s per wall-clock hour\n",
                 s.gas_s,
                 s.wall_s,
                 s.wall_s > 0 ? 100.0 * s.gas_s / s.wall_s : 0.0,
                 s.gas_timing.void_fraction_s,
                 s.gas_timing.gas_step_s,
                 s.gas_timing.exchange_s,
                 static_cast<long long>(s.gas_timing.exchanges),
                 s.wall_s > 0 ? 3600.0 * s.simulated_s / s.wall_s : 0.0);
  if (!f.quiet) print_run_files(f.out);
  return 0;
}

}  // namespace

void register_simulate(CLI::App& app, Runner& run) {
  auto flags = std::make_shared<SimulateFlags>();
  CLI::App* sub =
      app.add_subcommand("simulate", "DEM simulation of the shaken binary bed (docs/generator.md)");
  sub->add_option("--preset", flags->preset, "small (reduced bed) or paper (Section 2B)")
      ->check(CLI::IsMember({"small", "paper"}));
  sub->add_option("--config", flags->config, "TOML configuration (keys: --print-config)")
      ->check(CLI::ExistingFile);
  sub->add_option(
      "--set", flags->sets, "key=value override (repeatable), e.g. contact.friction=0.1");
  sub->add_option("--out", flags->out, "run folder to write");
  sub->add_option(
         "--initial", flags->initial, "initial particles: LIGGGHTS dump custom or toolkit HDF5")
      ->check(CLI::ExistingFile);
  sub->add_option("--initial-snapshot",
                  flags->initial_snapshot,
                  "which snapshot of --initial: 0 the first (default), -1 the last, -2 ...");
  sub->add_option("--resume",
                  flags->resume,
                  "continue the run in this folder from its checkpoint (a --sweep folder: its "
                  "unfinished runs)")
      ->check(CLI::ExistingDirectory);
  sub->add_option(
      "--export-liggghts", flags->export_dir, "write a LIGGGHTS 3.8 deck of the set-up here");
  sub->add_option(
      "--sweep", flags->sweep, "key=v1,v2,...: one run per value into --out DIR/<key>=<value>/");
  sub->add_flag("--print-config",
                flags->print_config,
                "print every key as TOML (value, unit, meaning), loadable with --config");
  sub->add_flag("--force", flags->force, "overwrite an existing run (or sweep) folder");
  sub->add_flag("--unstable-dt",
                flags->unstable_dt,
                "accept dt_s above the stability limit (0.3 Rayleigh times of the smallest grain)");
  sub->add_flag("--quiet", flags->quiet, "no progress line");
  add_progress_flag(*sub, flags->progress);
  // Runs after a subcommand's callback (simulate fluidisation), which has then set `run`.
  sub->callback([flags, &run, sub] {
    if (sub->get_subcommands().empty()) run = [flags] { return run_simulate(*flags); };
  });
}

}  // namespace fingering::app
