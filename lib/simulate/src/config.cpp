// The config's file and command-line forms: core/settings.hpp over the config's table (its
// sections' keys, config.hpp), plus the informative top-level "preset" and the cross-key checks.
#include "fingering/simulate/config.hpp"

#include <algorithm>

#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"

namespace fingering::simulate {
namespace {

/// The top-level key `preset` (informative only: the values under it are what counts).
core::OtherTomlKey preset_key(Config& c) {
  return
      [&c](const std::string& key, const std::optional<std::string>& s, const std::string& where) {
        if (key != "preset") return false;
        if (!s || (*s != "small" && *s != "paper" && *s != "custom"))
          throw InputError(where + ": preset must be \"small\", \"paper\" or \"custom\"");
        c.preset = *s;
        return true;
      };
}

}  // namespace

std::vector<std::string> known_keys() {
  Config c;
  return core::field_keys(core::field_table(c));
}

std::string closest_key(const std::string& key) {
  Config c;
  return core::closest_field_key(core::field_table(c), key);
}

void load_toml_text(Config& c, const std::string& text, const std::string& where) {
  core::load_toml_text(core::field_table(c), text, where, c.explicitly_set, preset_key(c));
}

void load_toml_file(Config& c, const std::filesystem::path& path) {
  core::load_toml_file(core::field_table(c), path, c.explicitly_set, preset_key(c));
}

void apply_set(Config& c, const std::string& assignment, const std::string& what) {
  c.explicitly_set.insert(
      core::apply_assignment(core::field_table(c), assignment, what, "contact.friction=0.1"));
}

void validate(const Config& c) {
  if (c.light.type == c.heavy.type)
    throw InputError("light.type and heavy.type must differ (both " + std::to_string(c.light.type) +
                     ")");
  const double dmax = std::max(c.light.diameter_m * (1 + c.light.size_spread),
                               c.heavy.diameter_m * (1 + c.heavy.size_spread));
  if (c.container.width < 2 * dmax || c.container.depth < dmax)
    throw InputError(
        "container.width_m / container.depth_m: the container must be wider than the particles");
  if (c.run.snapshot_interval_s < c.run.dt_s)
    throw InputError("snapshot_interval_s must be at least dt_s");
  if (c.insertion.friction < 0.0 && c.insertion.friction != -1.0)
    throw InputError("insertion.friction = " + number_text(c.insertion.friction) +
                     ": expected -1 (the run's own friction) or a friction >= 0");
}

std::string to_toml(const Config& in) {
  Config c = in;
  return "# fingering simulate: effective configuration (SI units; every key, with its unit)\n"
         "preset = \"" +
         c.preset + "\"\n" + core::sectioned_toml(core::field_table(c));
}

std::string describe(const Config& in) {
  Config c = in;
  return core::flat_toml(core::field_table(c));
}

std::string to_flat_toml(const Config& c) {
  return "# fingering simulate: configuration (SI units; TOML, loads back as a config file)\n"
         "preset = \"" +
         c.preset + "\"\n" + describe(c);
}

}  // namespace fingering::simulate
