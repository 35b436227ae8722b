#pragma once
// Flags shared by the commands that read particle snapshots (dumps, render): the input files and
// their format, the DEM time step of dumps without a time column, and the heavy/light rule.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fingering/particles/snapshot_source.hpp"
#include "fingering/phases/phases.hpp"

namespace fingering::app {

struct ParticleFlags {
  std::vector<std::filesystem::path> inputs;
  std::string format = "auto";
  std::string units;  // a LAMMPS unit style; empty = si (what LIGGGHTS writes)
  double dt = 0;
  phases::PhaseRule rule;  // types and density bound directly; the radius is given in mm
  double radius_threshold_mm = 0;
  bool dt_given = false, radius_given = false, density_given = false;
  /// The config.toml of `fingering simulate` runs given as inputs (a run folder or its
  /// particles.h5); the heavy/light types and dt came from it where no flag gave them.
  std::filesystem::path run_config;
};

/// The run behind an input: `path` itself when it is a folder with config.toml, the folder of
/// a particles.h5 that has a config.toml beside it; nullopt otherwise.
std::optional<std::filesystem::path> run_folder_of(const std::filesystem::path& path);

/// What a run's config.toml says about reading its snapshots.
struct RunConfig {
  int heavy_type = 0, light_type = 0;
  double dt_s = 0;  // 0: chosen by the run (the snapshots carry their times)
};
/// Reads heavy.type, light.type and dt_s (only those keys) with toml++; InputError naming the
/// file and key for a missing or malformed one.
RunConfig read_run_config(const std::filesystem::path& config_toml);

/// The positional inputs (described by `inputs_help`), --format, --dt, --heavy-type,
/// --light-type, --radius-threshold-mm, --density-threshold.
void add_particle_flags(CLI::App& cmd, ParticleFlags& f, const std::string& inputs_help);
/// In the command's callback: which of the flags whose 0 means "not given" were given; and
/// inputs that are simulate runs (run_folder_of) become their particles.h5, with the types and
/// dt of their config.toml where no flag gives them (several runs must agree).
void note_given(const CLI::App& cmd, ParticleFlags& f);
/// Checks the values (a flag whose 0 means "not given" only when given) and returns the rule in
/// SI, its messages naming the flags (phases::validate: exactly one criterion).
phases::PhaseRule phase_rule(const ParticleFlags& f);
/// The format, units and time step for particles::open_snapshots (the caller adds contact files).
particles::SnapshotSourceOptions source_options(const ParticleFlags& f);
/// dt_s, format, units, run_config (when used), heavy_types, light_types, radius_threshold_mm,
/// density_threshold_kg_m3.
nlohmann::json to_json(const ParticleFlags& f);

}  // namespace fingering::app
