#include "particle_flags.hpp"

#include <toml++/toml.h>

#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/units.hpp"
#include "fingering/particles/format.hpp"

namespace fingering::app {

void add_particle_flags(CLI::App& cmd, ParticleFlags& f, const std::string& inputs_help) {
  cmd.add_option("inputs",
                 f.inputs,
                 inputs_help +
                     "; or a `fingering simulate` run folder (its particles.h5, with the "
                     "types and dt of its config.toml)")
      ->required()
      ->check(CLI::ExistingPath);
  cmd.add_option(
         "--format", f.format, "auto, custom (LIGGGHTS dump custom; also dump_custom) or hdf5")
      ->check(CLI::IsMember({"auto", "custom", "dump_custom", "hdf5"}))
      ->capture_default_str();
  std::string styles;
  for (const auto& u : particles::unit_styles()) styles += (styles.empty() ? "" : ", ") + u;
  cmd.add_option("--units",
                 f.units,
                 "LAMMPS unit style of text dumps that do not name theirs (ITEM: UNITS): " +
                     styles + " (default si, as LIGGGHTS writes; lj has no SI size)")
      ->type_name("STYLE");
  cmd.add_option("--dt", f.dt, "DEM time step, s: time = step * dt (unless a time column)");
  cmd.add_option("--heavy-type", f.rule.heavy_types, "particle types of the heavy phase");
  cmd.add_option("--light-type", f.rule.light_types, "particle types of the light phase");
  cmd.add_option(
      "--radius-threshold-mm", f.radius_threshold_mm, "or: heavy if radius below this, mm");
  cmd.add_option("--density-threshold",
                 f.rule.density_threshold_kg_m3,
                 "or: heavy if density above this, kg/m^3");
}

std::optional<std::filesystem::path> run_folder_of(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    if (fs::is_regular_file(path / "config.toml", ec)) return path;
    return std::nullopt;
  }
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  if (path.filename() == "particles.h5" && fs::is_regular_file(dir / "config.toml", ec)) return dir;
  return std::nullopt;
}

RunConfig read_run_config(const std::filesystem::path& config_toml) {
  const std::string where = config_toml.string();
  toml::table t;
  try {
    t = toml::parse_file(where);
  } catch (const toml::parse_error& e) {
    throw InputError(where + ":" + std::to_string(e.source().begin.line) + ": " +
                     std::string(e.description()));
  }
  const auto integer = [&](const char* key) {
    const auto v = t.at_path(key).value<std::int64_t>();
    if (!v || *v < 1 || *v > 255) {
      throw InputError(where + ": expected '" + key +
                       "' = an atom type 1 to 255 (a simulate run's config.toml)");
    }
    return static_cast<int>(*v);
  };
  RunConfig r;
  r.heavy_type = integer("heavy.type");
  r.light_type = integer("light.type");
  const auto dt = t.at_path("dt_s").value<double>();
  if (!dt || !(*dt >= 0)) {
    throw InputError(where +
                     ": expected 'dt_s' = a time step >= 0 s (a simulate run's config.toml)");
  }
  r.dt_s = *dt;
  return r;
}

namespace {

// Inputs that are simulate runs -> their particles.h5, and their config where no flag speaks.
void resolve_runs(ParticleFlags& f) {
  std::optional<RunConfig> config;
  for (auto& input : f.inputs) {
    std::error_code ec;
    const auto run = run_folder_of(input);
    if (!run) {
      if (std::filesystem::is_directory(input, ec)) {
        throw InputError(input.string() +
                         ": a folder without config.toml; expected a particle file or a "
                         "`fingering simulate` run folder");
      }
      continue;
    }
    const std::filesystem::path cfg = *run / "config.toml";
    if (std::filesystem::is_directory(input, ec)) {
      input = *run / "particles.h5";
      if (!std::filesystem::is_regular_file(input, ec)) {
        throw InputError(run->string() +
                         ": a simulate run folder without particles.h5 (not finished? resume it "
                         "with fingering simulate --resume " +
                         run->string() + ")");
      }
    }
    const RunConfig c = read_run_config(cfg);
    if (config && (c.heavy_type != config->heavy_type || c.light_type != config->light_type)) {
      throw InputError(cfg.string() + ": heavy.type " + std::to_string(c.heavy_type) +
                       " / light.type " + std::to_string(c.light_type) + " differ from " +
                       f.run_config.string() + " (" + std::to_string(config->heavy_type) + " / " +
                       std::to_string(config->light_type) + "); give --heavy-type/--light-type");
    }
    if (!config) f.run_config = cfg;
    config = c;
  }
  if (!config) return;
  const bool rule_given = !f.rule.heavy_types.empty() || !f.rule.light_types.empty() ||
                          f.radius_given || f.density_given;
  if (!rule_given) {
    f.rule.heavy_types = {config->heavy_type};
    f.rule.light_types = {config->light_type};
  }
  if (!f.dt_given && config->dt_s > 0) {
    f.dt = config->dt_s;
    f.dt_given = true;
  }
}

}  // namespace

void note_given(const CLI::App& cmd, ParticleFlags& f) {
  f.dt_given = cmd.count("--dt") > 0;
  f.radius_given = cmd.count("--radius-threshold-mm") > 0;
  f.density_given = cmd.count("--density-threshold") > 0;
  resolve_runs(f);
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
  if (!f.units.empty()) o.units = particles::unit_style(f.units, "--units");
  o.names.units = "--units";
  return o;
}

nlohmann::json to_json(const ParticleFlags& f) {
  nlohmann::json j = {{"dt_s", f.dt},
                      {"format", f.format},
                      {"units", f.units.empty() ? "si" : f.units},
                      {"heavy_types", f.rule.heavy_types},
                      {"light_types", f.rule.light_types},
                      {"radius_threshold_mm", f.radius_threshold_mm},
                      {"density_threshold_kg_m3", f.rule.density_threshold_kg_m3}};
  if (!f.run_config.empty()) j["run_config"] = f.run_config.string();
  return j;
}

}  // namespace fingering::app
