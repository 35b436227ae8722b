#pragma once
// Configuration of `fingering simulate`: a struct of sections, each declaring its keys (TOML
// sections are the part before the first dot) with type, unit, default, allowed range and
// meaning beside its struct (core/settings.hpp). Loaded from TOML, overridden by
// "--set key=value", printed by --print-config and written as the run's effective config.toml.
// All values SI.
//
// Unknown keys, wrong types and values out of range are InputError naming the file or flag and
// the key (for an unknown key also the closest known one).
#include <cstdint>
#include <filesystem>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "fingering/core/settings.hpp"
#include "fingering/dem/settings.hpp"
#include "fingering/gas/options.hpp"

namespace fingering::simulate {

/// The run's own keys (the file's top level, before the engine's): its times and seed.
struct RunSettings {
  double duration_s = 0.5;
  double dt_s = 1e-5;  ///< 0: derived from the Rayleigh time x dt_safety
  double dt_safety = 0.15;
  double snapshot_interval_s = 0.05;
  double checkpoint_interval_s = 0.1;
  double log_interval_s = 0.005;
  std::int64_t seed = 1;
};

struct SpeciesConfig {
  int type = 1;
  double diameter_m = 1.7e-3;
  double size_spread = 0.1;  ///< radii uniform in d/2 (1 +- spread)
  double density_kg_per_m3 = 2500.0;
  double layer_height_m = 0.01;  ///< settled layer height to pour (0: none)
};

/// How the layers are poured and an --initial file is accepted (insertion.*).
struct InsertionSettings {
  double packing_fraction = 0.6;
  double settle_time_s = 0.15;
  double max_overlap_fraction = 0.1;
  /// Particle-particle and particle-wall friction while the layers are poured and settle;
  /// -1: the run's own (contact.friction, wall.friction). A pour with less friction packs
  /// denser, as a pour in LIGGGHTS with a lowered coefficientFriction does: the way to reach a
  /// set solid fraction (the paper's ~0.6) with the run's friction (docs/paper-reproduction.md).
  double friction = -1.0;
};

/// The run folder's files (output.*).
struct OutputSettings {
  std::int64_t compression_level = 1;
};

/// The whole configuration: one section per owner. The engine's sections (threads, gravity and
/// skin; container and vibration; contact; wall) are declared in lib/dem (dem/settings.hpp), the
/// gas's in lib/gas (gas/options.hpp), the run's own below; each key once, beside its struct.
struct Config {
  std::string preset = "small";
  RunSettings run;
  dem::EngineSettings engine;  ///< threads, gravity, neighbour skin (top-level keys)
  /// container.* and vibration.* (the DEM-only test bed of 40 x 6 x 60 mm, A = 1 mm, f = 10 Hz).
  dem::ContainerGeometry container{0.0, 0.0, 0.0, 0.04, 0.006, 0.06, false, false, 1e-3, 10.0};
  dem::ParticleContact contact;
  dem::WallContact wall;
  // species: light (bottom layer) and heavy (top layer)
  SpeciesConfig light{1, 1.70e-3, 0.1, 2500.0, 0.01};
  SpeciesConfig heavy{2, 1.16e-3, 0.1, 6000.0, 0.01};
  InsertionSettings insertion;
  OutputSettings output;
  /// The gas (docs/gas.md; paper's values; off unless set, so DEM-only runs stay as they were).
  gas::GasOptions gas{false};

  /// Keys given explicitly (file or --set), e.g. to know whether the container was set.
  std::set<std::string> explicitly_set;
};

template <class F>
void for_each_field(RunSettings& r, F&& f) {
  using core::FieldInfo;
  using core::FieldRef;
  constexpr double inf = std::numeric_limits<double>::infinity();
  f(
      FieldInfo{
          "duration_s", "s", "simulated time after the initial state (vibration on)", 0, inf, true},
      FieldRef{&r.duration_s});
  f(
      FieldInfo{
          "dt_s", "s", "time step; 0: Rayleigh time of the smallest particle x dt_safety", 0, inf},
      FieldRef{&r.dt_s});
  f(FieldInfo{"dt_safety", "1", "fraction of the Rayleigh time used when dt_s = 0", 0, 1, true},
    FieldRef{&r.dt_safety});
  f(FieldInfo{"snapshot_interval_s", "s", "time between snapshots in particles.h5", 0, inf, true},
    FieldRef{&r.snapshot_interval_s});
  f(
      FieldInfo{
          "checkpoint_interval_s", "s", "time between checkpoints (for --resume)", 0, inf, true},
      FieldRef{&r.checkpoint_interval_s});
  f(FieldInfo{"log_interval_s", "s", "time between rows of log.csv", 0, inf, true},
    FieldRef{&r.log_interval_s});
  f(FieldInfo{"seed", "1", "seed of the initial state (sizes, positions)", 0, 9.0e18},
    FieldRef{&r.seed});
}

/// The keys of one species: light.* (`light`) or heavy.*.
template <class F>
void for_each_species_field(SpeciesConfig& sp, bool light, F&& f) {
  using core::FieldInfo;
  using core::FieldRef;
  constexpr double inf = std::numeric_limits<double>::infinity();
  f(
      FieldInfo{
          light ? "light.type" : "heavy.type", "1", "atom type written to the snapshots", 1, 255},
      FieldRef{&sp.type});
  f(FieldInfo{light ? "light.diameter_m" : "heavy.diameter_m", "m", "mean diameter", 0, inf, true},
    FieldRef{&sp.diameter_m});
  f(FieldInfo{light ? "light.size_spread" : "heavy.size_spread",
              "1",
              "radii uniform in d/2 (1 +- spread)",
              0,
              0.5},
    FieldRef{&sp.size_spread});
  f(FieldInfo{light ? "light.density_kg_per_m3" : "heavy.density_kg_per_m3",
              "kg/m^3",
              "particle density",
              0,
              1e5,  // osmium, the densest solid, is 22,600 (kMaxParticleDensity, initial.hpp)
              true},
    FieldRef{&sp.density_kg_per_m3});
  f(FieldInfo{light ? "light.layer_height_m" : "heavy.layer_height_m",
              "m",
              light ? "settled height of the bottom (light) layer; 0: none"
                    : "settled height of the top (heavy) layer; 0: none",
              0,
              inf},
    FieldRef{&sp.layer_height_m});
}

template <class F>
void for_each_field(InsertionSettings& s, F&& f) {
  using core::FieldInfo;
  using core::FieldRef;
  constexpr double inf = std::numeric_limits<double>::infinity();
  f(FieldInfo{"insertion.packing_fraction",
              "1",
              "solid fraction assumed to count the particles of a layer",
              0,
              0.74,
              true},
    FieldRef{&s.packing_fraction});
  f(FieldInfo{"insertion.settle_time_s", "s", "settling time after pouring each layer", 0, inf},
    FieldRef{&s.settle_time_s});
  f(FieldInfo{"insertion.max_overlap_fraction",
              "1",
              "largest overlap / smaller radius accepted in an --initial file",
              0,
              1},
    FieldRef{&s.max_overlap_fraction});
  f(FieldInfo{"insertion.friction",
              "1",
              "friction (particles and walls) while pouring and settling; -1: the run's own",
              -1,
              inf},
    FieldRef{&s.friction});
}

template <class F>
void for_each_field(OutputSettings& s, F&& f) {
  f(core::FieldInfo{"output.compression_level", "1", "gzip level of particles.h5 (0..9)", 0, 9},
    core::FieldRef{&s.compression_level});
}

/// Every key of the config, section by section, in the order of the files it writes.
template <class F>
void for_each_field(Config& c, F&& f) {
  for_each_field(c.run, f);
  dem::for_each_field(c.engine, f);
  dem::for_each_field(c.container, f);
  dem::for_each_field(c.contact, f);
  dem::for_each_field(c.wall, f);
  for_each_species_field(c.light, true, f);
  for_each_species_field(c.heavy, false, f);
  for_each_field(c.insertion, f);
  for_each_field(c.output, f);
  gas::for_each_field(c.gas, f);
}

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
