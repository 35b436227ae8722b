#include "fingering/simulate/config.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <variant>

#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"

namespace fingering::simulate {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct FieldInfo {
  const char* key;
  const char* unit;
  const char* meaning;
  double lo = -kInf;  ///< allowed range (numbers)
  double hi = kInf;
  bool lo_open = false;  ///< lo itself excluded
};

using Ref = std::variant<double*, std::int64_t*, int*, bool*>;

template <class F>
void for_each_field(Config& c, F&& f) {
  f(FieldInfo{"duration_s",
              "s",
              "simulated time after the initial state (vibration on)",
              0,
              kInf,
              true},
    Ref{&c.duration_s});
  f(
      FieldInfo{
          "dt_s", "s", "time step; 0: Rayleigh time of the smallest particle x dt_safety", 0, kInf},
      Ref{&c.dt_s});
  f(FieldInfo{"dt_safety", "1", "fraction of the Rayleigh time used when dt_s = 0", 0, 1, true},
    Ref{&c.dt_safety});
  f(FieldInfo{"snapshot_interval_s", "s", "time between snapshots in particles.h5", 0, kInf, true},
    Ref{&c.snapshot_interval_s});
  f(
      FieldInfo{
          "checkpoint_interval_s", "s", "time between checkpoints (for --resume)", 0, kInf, true},
      Ref{&c.checkpoint_interval_s});
  f(FieldInfo{"log_interval_s", "s", "time between rows of log.csv", 0, kInf, true},
    Ref{&c.log_interval_s});
  f(FieldInfo{"seed", "1", "seed of the initial state (sizes, positions)", 0, 9.0e18},
    Ref{&c.seed});
  f(
      FieldInfo{
          "threads", "1", "OpenMP threads (results are bit-identical for the same count)", 1, 1024},
      Ref{&c.threads});
  f(
      FieldInfo{
          "gravity_m_per_s2", "m/s^2", "gravitational acceleration (magnitude, along -z)", 0, kInf},
      Ref{&c.gravity_m_per_s2});
  f(FieldInfo{"skin_m", "m", "neighbour-list skin", 0, kInf, true}, Ref{&c.skin_m});
  f(FieldInfo{"container.width_m", "m", "inner size along x", 0, kInf, true},
    Ref{&c.container_width_m});
  f(FieldInfo{"container.depth_m", "m", "inner size along y (front to back)", 0, kInf, true},
    Ref{&c.container_depth_m});
  f(
      FieldInfo{
          "container.height_m", "m", "inner height (lid position when lid = true)", 0, kInf, true},
      Ref{&c.container_height_m});
  f(
      FieldInfo{
          "container.x0_m", "m", "x of the left wall (with --initial: the file's box unless set)"},
      Ref{&c.container_x0_m});
  f(FieldInfo{"container.y0_m", "m", "y of the front wall"}, Ref{&c.container_y0_m});
  f(FieldInfo{"container.z0_m", "m", "z of the bottom at rest"}, Ref{&c.container_z0_m});
  f(FieldInfo{"container.periodic_x", "bool", "periodic along x (no side walls)"},
    Ref{&c.container_periodic_x});
  f(FieldInfo{"container.lid", "bool", "a lid at z0 + height"}, Ref{&c.container_lid});
  f(FieldInfo{"vibration.amplitude_m", "m", "container motion z(t) = A sin(2 pi f t)", 0, kInf},
    Ref{&c.vibration_amplitude_m});
  f(FieldInfo{"vibration.frequency_hz", "Hz", "vibration frequency f", 0, kInf},
    Ref{&c.vibration_frequency_hz});
  f(FieldInfo{"vibration.ramp_s",
              "s",
              "amplitude grows linearly from 0 over this time (0: full amplitude at t = 0)",
              0,
              kInf},
    Ref{&c.vibration_ramp_s});
  f(FieldInfo{"contact.youngs_modulus_pa", "Pa", "Young's modulus of the particles", 0, kInf, true},
    Ref{&c.contact_youngs_modulus_pa});
  f(FieldInfo{"contact.poisson_ratio", "1", "Poisson ratio of the particles", -1, 0.5, true},
    Ref{&c.contact_poisson_ratio});
  f(
      FieldInfo{
          "contact.restitution", "1", "particle-particle coefficient of restitution", 0, 1, true},
      Ref{&c.contact_restitution});
  f(FieldInfo{"contact.friction", "1", "particle-particle Coulomb friction mu_p", 0, kInf},
    Ref{&c.contact_friction});
  f(FieldInfo{"contact.rolling_friction",
              "1",
              "particle-particle rolling friction (LIGGGHTS cdt), 0: off",
              0,
              kInf},
    Ref{&c.contact_rolling_friction});
  f(
      FieldInfo{
          "contact.limit_force",
          "bool",
          "clip the normal force at 0, particles and walls (LIGGGHTS limitForce; off as there)"},
      Ref{&c.contact_limit_force});
  f(FieldInfo{"wall.youngs_modulus_pa", "Pa", "Young's modulus of the walls", 0, kInf, true},
    Ref{&c.wall_youngs_modulus_pa});
  f(FieldInfo{"wall.poisson_ratio", "1", "Poisson ratio of the walls", -1, 0.5, true},
    Ref{&c.wall_poisson_ratio});
  f(FieldInfo{"wall.restitution", "1", "particle-wall coefficient of restitution", 0, 1, true},
    Ref{&c.wall_restitution});
  f(FieldInfo{"wall.friction", "1", "particle-wall Coulomb friction", 0, kInf},
    Ref{&c.wall_friction});
  f(
      FieldInfo{
          "wall.rolling_friction", "1", "particle-wall rolling friction (cdt), 0: off", 0, kInf},
      Ref{&c.wall_rolling_friction});
  for (auto [name, sp] :
       {std::pair<const char*, SpeciesConfig*>{"light", &c.light}, {"heavy", &c.heavy}}) {
    const bool light = std::string(name) == "light";
    f(
        FieldInfo{
            light ? "light.type" : "heavy.type", "1", "atom type written to the snapshots", 1, 255},
        Ref{&sp->type});
    f(
        FieldInfo{
            light ? "light.diameter_m" : "heavy.diameter_m", "m", "mean diameter", 0, kInf, true},
        Ref{&sp->diameter_m});
    f(FieldInfo{light ? "light.size_spread" : "heavy.size_spread",
                "1",
                "radii uniform in d/2 (1 +- spread)",
                0,
                0.5},
      Ref{&sp->size_spread});
    f(FieldInfo{light ? "light.density_kg_per_m3" : "heavy.density_kg_per_m3",
                "kg/m^3",
                "particle density",
                0,
                kInf,
                true},
      Ref{&sp->density_kg_per_m3});
    f(FieldInfo{light ? "light.layer_height_m" : "heavy.layer_height_m",
                "m",
                light ? "settled height of the bottom (light) layer; 0: none"
                      : "settled height of the top (heavy) layer; 0: none",
                0,
                kInf},
      Ref{&sp->layer_height_m});
  }
  f(FieldInfo{"insertion.packing_fraction",
              "1",
              "solid fraction assumed to count the particles of a layer",
              0,
              0.74,
              true},
    Ref{&c.insertion_packing_fraction});
  f(FieldInfo{"insertion.settle_time_s", "s", "settling time after pouring each layer", 0, kInf},
    Ref{&c.insertion_settle_time_s});
  f(FieldInfo{"insertion.max_overlap_fraction",
              "1",
              "largest overlap / smaller radius accepted in an --initial file",
              0,
              1},
    Ref{&c.insertion_max_overlap_fraction});
  f(FieldInfo{"output.compression_level", "1", "gzip level of particles.h5 (0..9)", 0, 9},
    Ref{&c.output_compression_level});
  // Gas keys take any number here: gas::validate checks them with reasons (docs/gas.md).
  f(FieldInfo{"gas.enabled", "bool", "couple the locally averaged gas (CFD-DEM, docs/gas.md)"},
    Ref{&c.gas_enabled});
  f(FieldInfo{"gas.inlet_velocity_m_per_s",
              "m/s",
              "superficial gas velocity U at the distributor, relative to the container"},
    Ref{&c.gas_inlet_velocity_m_per_s});
  f(FieldInfo{"gas.cell_size_m",
              "m",
              "cubic CFD cell; must divide the container and exceed the largest particle"},
    Ref{&c.gas_cell_size_m});
  f(FieldInfo{"gas.density_kg_per_m3", "kg/m^3", "gas density rho_f"},
    Ref{&c.gas_density_kg_per_m3});
  f(FieldInfo{"gas.viscosity_pa_s", "Pa s", "gas dynamic viscosity mu_f"},
    Ref{&c.gas_viscosity_pa_s});
  f(FieldInfo{"gas.outlet_pressure_pa", "Pa", "fixed (absolute) pressure at the top"},
    Ref{&c.gas_outlet_pressure_pa});
  f(FieldInfo{"gas.coupling_interval_s",
              "s",
              "CFD step = time between exchanges; a whole multiple of dt_s"},
    Ref{&c.gas_coupling_interval_s});
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      cur[j] =
          std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0u : 1u)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string format_double(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eEni") == std::string::npos) s += ".0";
  return s;
}

std::string value_text(const Ref& ref) {
  return std::visit(
      [](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>)
          return format_double(*p);
        else if constexpr (std::is_same_v<T, bool>)
          return *p ? "true" : "false";
        else
          return std::to_string(*p);
      },
      ref);
}

void check_range(const FieldInfo& info, double v, const std::string& where) {
  // TOML spells inf and nan (and --set refuses both); no key means anything infinite, and an
  // infinite duration, size or modulus would make the run loop forever or size unbounded grids.
  if (!std::isfinite(v)) {
    throw InputError(where + ": " + info.key + " = " + format_double(v) +
                     " is not a finite number (" + info.unit + ")");
  }
  const bool low = info.lo_open ? !(v > info.lo) : !(v >= info.lo);
  if (low || !(v <= info.hi)) {
    std::string range = std::string(info.lo_open ? "(" : "[") + format_double(info.lo) + ", " +
                        (std::isinf(info.hi) ? std::string("inf)") : format_double(info.hi) + "]");
    throw InputError(where + ": " + info.key + " = " + format_double(v) + " is outside " + range +
                     " (" + info.unit + ")");
  }
}

bool find_field(Config& c, const std::string& key, FieldInfo& info, Ref& ref) {
  bool found = false;
  for_each_field(c, [&](const FieldInfo& i, Ref r) {
    if (!found && key == i.key) {
      info = i;
      ref = r;
      found = true;
    }
  });
  return found;
}

[[noreturn]] void unknown_key(const std::string& where, const std::string& key) {
  throw InputError(where + ": unknown key '" + key + "' (closest known key: '" + closest_key(key) +
                   "')");
}

void set_from_node(Config& c,
                   const std::string& key,
                   const toml::node& node,
                   const std::string& where) {
  FieldInfo info{};
  Ref ref;
  if (!find_field(c, key, info, ref)) unknown_key(where, key);
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) {
          double v = 0.0;
          if (auto d = node.value_exact<double>())
            v = *d;
          else if (auto n = node.value_exact<std::int64_t>())
            v = static_cast<double>(*n);
          else
            throw InputError(where + ": " + key + " must be a number (" + info.unit + ")");
          check_range(info, v, where);
          *p = v;
        } else if constexpr (std::is_same_v<T, bool>) {
          auto b = node.value_exact<bool>();
          if (!b) throw InputError(where + ": " + key + " must be true or false");
          *p = *b;
        } else {
          auto n = node.value_exact<std::int64_t>();
          if (!n) throw InputError(where + ": " + key + " must be an integer");
          check_range(info, static_cast<double>(*n), where);
          *p = static_cast<T>(*n);
        }
      },
      ref);
  c.explicitly_set.insert(key);
}

}  // namespace

std::vector<std::string> known_keys() {
  Config c;
  std::vector<std::string> keys;
  for_each_field(c, [&](const FieldInfo& i, Ref) { keys.emplace_back(i.key); });
  return keys;
}

std::string closest_key(const std::string& key) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const std::string& k : known_keys()) {
    // Compare with the whole key and with its part after the section (a missing section).
    std::size_t d = edit_distance(key, k);
    const auto dot = k.find('.');
    if (dot != std::string::npos && key.find('.') == std::string::npos)
      d = std::min(d, edit_distance(key, k.substr(dot + 1)) + 1);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

void load_toml_text(Config& c, const std::string& text, const std::string& where) {
  toml::table table;
  try {
    table = toml::parse(text, where);
  } catch (const toml::parse_error& e) {
    throw InputError(where + ":" + std::to_string(e.source().begin.line) + ": " +
                     std::string(e.description()));
  }
  auto place = [&](const toml::node& n) {
    return where + ":" + std::to_string(n.source().begin.line);
  };
  for (const auto& [k, v] : table) {
    const std::string key(k.str());
    if (const toml::table* sub = v.as_table()) {
      for (const auto& [k2, v2] : *sub) {
        const std::string full = key + "." + std::string(k2.str());
        if (v2.is_table()) unknown_key(place(v2), full);
        set_from_node(c, full, v2, place(v2));
      }
    } else {
      if (key == "preset") {
        auto s = v.value_exact<std::string>();
        if (!s || (*s != "small" && *s != "paper" && *s != "custom"))
          throw InputError(place(v) + ": preset must be \"small\", \"paper\" or \"custom\"");
        c.preset = *s;  // informative only: the values below it are what counts
        continue;
      }
      set_from_node(c, key, v, place(v));
    }
  }
}

void load_toml_file(Config& c, const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open the config file");
  std::ostringstream ss;
  ss << in.rdbuf();
  load_toml_text(c, ss.str(), path.string());
}

void apply_set(Config& c, const std::string& assignment, const std::string& what) {
  const auto eq = assignment.find('=');
  const std::string where = what + " " + assignment;
  if (eq == std::string::npos || eq == 0)
    throw InputError(where + ": expected key=value (e.g. contact.friction=0.1)");
  std::string key = assignment.substr(0, eq);
  std::string value = assignment.substr(eq + 1);
  auto trim = [](std::string& s) {
    s.erase(0, s.find_first_not_of(" \t"));
    s.erase(s.find_last_not_of(" \t") + 1);
  };
  trim(key);
  trim(value);
  FieldInfo info{};
  Ref ref;
  if (!find_field(c, key, info, ref)) unknown_key(what, key);
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) {
          const double v = parse_double(value, where);
          check_range(info, v, what);
          *p = v;
        } else if constexpr (std::is_same_v<T, bool>) {
          if (value == "true")
            *p = true;
          else if (value == "false")
            *p = false;
          else
            throw InputError(where + ": " + key + " must be true or false");
        } else {
          std::int64_t v = 0;
          const auto r = std::from_chars(value.data(), value.data() + value.size(), v);
          if (r.ec != std::errc() || r.ptr != value.data() + value.size())
            throw InputError(where + ": " + key + " must be an integer");
          check_range(info, static_cast<double>(v), what);
          *p = static_cast<T>(v);
        }
      },
      ref);
  c.explicitly_set.insert(key);
}

void validate(const Config& c) {
  if (c.light.type == c.heavy.type)
    throw InputError("light.type and heavy.type must differ (both " + std::to_string(c.light.type) +
                     ")");
  const double dmax = std::max(c.light.diameter_m * (1 + c.light.size_spread),
                               c.heavy.diameter_m * (1 + c.heavy.size_spread));
  if (c.container_width_m < 2 * dmax || c.container_depth_m < dmax)
    throw InputError(
        "container.width_m / container.depth_m: the container must be wider than the particles");
  if (c.snapshot_interval_s < c.dt_s) throw InputError("snapshot_interval_s must be at least dt_s");
}

std::string to_toml(const Config& in) {
  Config c = in;
  std::ostringstream out;
  out << "# fingering simulate: effective configuration (SI units; every key, with its unit)\n";
  out << "preset = \"" << c.preset << "\"\n";
  std::string section;
  for_each_field(c, [&](const FieldInfo& i, Ref r) {
    const std::string key = i.key;
    const auto dot = key.find('.');
    const std::string sec = dot == std::string::npos ? "" : key.substr(0, dot);
    const std::string name = dot == std::string::npos ? key : key.substr(dot + 1);
    if (sec != section) {
      out << "\n[" << sec << "]\n";
      section = sec;
    }
    out << name << " = " << value_text(r) << "  # [" << i.unit << "] " << i.meaning << "\n";
  });
  return out.str();
}

std::string describe(const Config& in) {
  Config c = in;
  std::ostringstream out;
  for_each_field(c, [&](const FieldInfo& i, Ref r) {
    out << i.key << " = " << value_text(r) << "  # [" << i.unit << "] " << i.meaning << "\n";
  });
  return out.str();
}

std::string to_flat_toml(const Config& c) {
  return "# fingering simulate: configuration (SI units; TOML, loads back as a config file)\n"
         "preset = \"" +
         c.preset + "\"\n" + describe(c);
}

}  // namespace fingering::simulate
