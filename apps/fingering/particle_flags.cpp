#include "particle_flags.hpp"

#include "fingering/core/checks.hpp"
#include "fingering/core/units.hpp"
#include "fingering/particles/format.hpp"

namespace fingering::app {

void add_particle_flags(CLI::App& cmd, ParticleFlags& f, const std::string& inputs_help) {
  cmd.add_option("inputs", f.inputs, inputs_help)->required()->check(CLI::ExistingFile);
  cmd.add_option(
         "--format", f.format, "auto, custom (LIGGGHTS dump custom; also dump_custom) or hdf5")
      ->check(CLI::IsMember({"auto", "custom", "dump_custom", "hdf5"}))
      ->capture_default_str();
  cmd.add_option("--dt", f.dt, "DEM time step, s: time = step * dt (unless a time column)");
  cmd.add_option("--heavy-type", f.rule.heavy_types, "particle types of the heavy phase");
  cmd.add_option("--light-type", f.rule.light_types, "particle types of the light phase");
  cmd.add_option(
      "--radius-threshold-mm", f.radius_threshold_mm, "or: heavy if radius below this, mm");
  cmd.add_option("--density-threshold",
                 f.rule.density_threshold_kg_m3,
                 "or: heavy if density above this, kg/m^3");
}

void note_given(const CLI::App& cmd, ParticleFlags& f) {
  f.dt_given = cmd.count("--dt") > 0;
  f.radius_given = cmd.count("--radius-threshold-mm") > 0;
  f.density_given = cmd.count("--density-threshold") > 0;
}

phases::PhaseRule phase_rule(const ParticleFlags& f) {
  if (f.dt_given)
    require_in_range(f.dt, Range::above(0, 1), "--dt", "DEM time steps are 1e-7 to 1e-3 s", "s");
  if (f.radius_given) {
    require_in_range(f.radius_threshold_mm,
                     Range::above(0, 1e3),
                     "--radius-threshold-mm",
                     "a particle radius",
                     "mm");
  }
  if (f.density_given) {
    require_in_range(f.rule.density_threshold_kg_m3,
                     Range::above(0, 1e5),
                     "--density-threshold",
                     "a particle density",
                     "kg/m^3");
  }
  phases::PhaseRule r = f.rule;
  r.radius_threshold_m = units::mm_to_m(f.radius_threshold_mm);
  r.names = {"--heavy-type", "--light-type", "--radius-threshold-mm", "--density-threshold"};
  phases::validate(r);
  return r;
}

particles::SnapshotSourceOptions source_options(const ParticleFlags& f) {
  particles::SnapshotSourceOptions o;
  if (f.format != "auto") o.format = particles::parse_particle_format(f.format, "--format");
  o.timestep_s = f.dt;
  return o;
}

nlohmann::json to_json(const ParticleFlags& f) {
  return {{"dt_s", f.dt},
          {"format", f.format},
          {"heavy_types", f.rule.heavy_types},
          {"light_types", f.rule.light_types},
          {"radius_threshold_mm", f.radius_threshold_mm},
          {"density_threshold_kg_m3", f.rule.density_threshold_kg_m3}};
}

}  // namespace fingering::app
