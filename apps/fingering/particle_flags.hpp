#pragma once
// Flags shared by the commands that read particle snapshots (dumps, render): the input files and
// their format, the DEM time step of dumps without a time column, and the heavy/light rule.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fingering/particles/snapshot_source.hpp"
#include "fingering/phases/phases.hpp"

namespace fingering::app {

struct ParticleFlags {
  std::vector<std::filesystem::path> inputs;
  std::string format = "auto";
  double dt = 0;
  phases::PhaseRule rule;  // types and density bound directly; the radius is given in mm
  double radius_threshold_mm = 0;
  bool dt_given = false, radius_given = false, density_given = false;
};

/// The positional inputs (described by `inputs_help`), --format, --dt, --heavy-type,
/// --light-type, --radius-threshold-mm, --density-threshold.
void add_particle_flags(CLI::App& cmd, ParticleFlags& f, const std::string& inputs_help);
/// In the command's callback: which of the flags whose 0 means "not given" were given.
void note_given(const CLI::App& cmd, ParticleFlags& f);
/// Checks the values (a flag whose 0 means "not given" only when given) and returns the rule in
/// SI, its messages naming the flags (phases::validate: exactly one criterion).
phases::PhaseRule phase_rule(const ParticleFlags& f);
/// The format and time step for particles::open_snapshots (the caller adds contact files).
particles::SnapshotSourceOptions source_options(const ParticleFlags& f);
/// dt_s, format, heavy_types, light_types, radius_threshold_mm, density_threshold_kg_m3.
nlohmann::json to_json(const ParticleFlags& f);

}  // namespace fingering::app
