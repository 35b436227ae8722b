#pragma once
// Configuration of `fingering simulate`: one flat table of keys (TOML sections are the part
// before the first dot), each with type, unit, default, allowed range and meaning. Loaded from
// TOML (toml++), overridden by "--set key=value", printed by --print-config and written as the
// run's effective config.toml. All values SI.
//
// Unknown keys, wrong types and values out of range are InputError naming the file or flag and
// the key (for an unknown key also the closest known one).
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace fingering::simulate {

struct SpeciesConfig {
  int type = 1;
  double diameter_m = 1.7e-3;
  double size_spread = 0.1;  ///< radii uniform in d/2 (1 +- spread)
  double density_kg_per_m3 = 2500.0;
  double layer_height_m = 0.01;  ///< settled layer height to pour (0: none)
};

struct Config {
  std::string preset = "small";
  double duration_s = 0.5;
  double dt_s = 1e-5;  ///< 0: derived from the Rayleigh time x dt_safety
  double dt_safety = 0.15;
  double snapshot_interval_s = 0.05;
  double checkpoint_interval_s = 0.1;
  double log_interval_s = 0.005;
  std::int64_t seed = 1;
  std::int64_t threads = 1;
  double gravity_m_per_s2 = 9.81;
  double skin_m = 2e-4;
  // container
  double container_width_m = 0.04, container_depth_m = 0.006, container_height_m = 0.06;
  double container_x0_m = 0.0, container_y0_m = 0.0, container_z0_m = 0.0;
  bool container_periodic_x = false;
  bool container_lid = false;
  // vibration
  double vibration_amplitude_m = 1e-3, vibration_frequency_hz = 10.0;
  // particle-particle contact
  double contact_youngs_modulus_pa = 5e6, contact_poisson_ratio = 0.2;
  double contact_restitution = 0.3, contact_friction = 0.3, contact_rolling_friction = 0.0;
  bool contact_limit_force = false;
  double vibration_ramp_s = 0.0;  ///< amplitude ramp at the start of the vibrated run  ///<
                                  ///< LIGGGHTS' limitForce, for particle and wall contacts
  // particle-wall contact
  double wall_youngs_modulus_pa = 5e6, wall_poisson_ratio = 0.2;
  double wall_restitution = 0.3, wall_friction = 0.3, wall_rolling_friction = 0.0;
  // species: light (bottom layer) and heavy (top layer)
  SpeciesConfig light{1, 1.70e-3, 0.1, 2500.0, 0.01};
  SpeciesConfig heavy{2, 1.16e-3, 0.1, 6000.0, 0.01};
  // initial state
  double insertion_packing_fraction = 0.6;
  double insertion_settle_time_s = 0.15;
  double insertion_max_overlap_fraction = 0.1;
  // output
  std::int64_t output_compression_level = 1;
  // gas (docs/gas.md; paper's values; off unless set, so DEM-only runs stay as they were)
  bool gas_enabled = false;
  double gas_inlet_velocity_m_per_s = 1.13;  ///< superficial, relative to the container
  double gas_cell_size_m = 5e-3;
  double gas_density_kg_per_m3 = 1.2;
  double gas_viscosity_pa_s = 1.8e-5;
  double gas_outlet_pressure_pa = 1.2e5;
  double gas_coupling_interval_s = 5e-4;

  /// Keys given explicitly (file or --set), e.g. to know whether the container was set.
  std::set<std::string> explicitly_set;
};

/// Presets: "small" (a coupled 100 x 5 mm bed that grows fingers in ~4 CPU-minutes; its values
/// are set in preset_config, not in the struct's defaults, which stay a DEM-only test bed) and
/// "paper" (Section 2B).
Config preset_config(const std::string& name, const std::string& what = "preset");
const std::vector<std::string>& preset_names();

/// Merges a TOML file into `c` (InputError "<file>:<line>: ..." on any problem).
void load_toml_file(Config& c, const std::filesystem::path& path);
void load_toml_text(Config& c, const std::string& text, const std::string& where);
/// Applies "key=value" (--set). The value is TOML-like: numbers, true/false, strings.
void apply_set(Config& c, const std::string& assignment, const std::string& what = "set");
/// Checks ranges and consistency (InputError naming the key).
void validate(const Config& c);

/// The effective config as TOML, every key with unit and meaning in a comment.
std::string to_toml(const Config& c);
/// One line per key, valid TOML with dotted keys: "key = value  # [unit] meaning".
std::string describe(const Config& c);
/// The preset line, then describe(): a whole config file that loads back to `c` (its values;
/// the keys all count as set), and one "key = value" per line to read with grep.
std::string to_flat_toml(const Config& c);
/// All known key names.
std::vector<std::string> known_keys();
/// The closest known key (edit distance), for messages.
std::string closest_key(const std::string& key);

}  // namespace fingering::simulate
