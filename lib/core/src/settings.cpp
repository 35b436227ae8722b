#include "fingering/core/settings.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <type_traits>

#include "fingering/core/checks.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"

namespace fingering::core {
namespace {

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

std::string value_text(const FieldRef& ref) {
  return std::visit(
      [](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>)
          return toml_double(*p);
        else if constexpr (std::is_same_v<T, bool>)
          return *p ? "true" : "false";
        else
          return std::to_string(*p);
      },
      ref);
}

void check_range(const FieldInfo& info, double v, const std::string& where) {
  // TOML spells inf and nan (and an assignment refuses both); no key means anything infinite,
  // and an infinite duration, size or modulus would make a run loop forever or size unbounded
  // grids.
  if (!std::isfinite(v)) {
    throw InputError(where + ": " + info.key + " = " + toml_double(v) +
                     " is not a finite number (" + info.unit + ")");
  }
  const bool low = info.lo_open ? !(v > info.lo) : !(v >= info.lo);
  if (low || !(v <= info.hi)) {
    std::string range = std::string(info.lo_open ? "(" : "[") + toml_double(info.lo) + ", " +
                        (std::isinf(info.hi) ? std::string("inf)") : toml_double(info.hi) + "]");
    throw InputError(where + ": " + info.key + " = " + toml_double(v) + " is outside " + range +
                     " (" + info.unit + ")");
  }
}

const Field* find_field(const FieldTable& table, const std::string& key) {
  for (const Field& f : table)
    if (key == f.info.key) return &f;
  return nullptr;
}

[[noreturn]] void unknown_key(const FieldTable& table,
                              const std::string& where,
                              const std::string& key) {
  throw InputError(where + ": unknown key '" + key + "' (closest known key: '" +
                   closest_field_key(table, key) + "')");
}

void set_from_node(const FieldTable& table,
                   const std::string& key,
                   const toml::node& node,
                   const std::string& where) {
  const Field* field = find_field(table, key);
  if (field == nullptr) unknown_key(table, where, key);
  const FieldInfo& info = field->info;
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
      field->ref);
}

}  // namespace

std::string toml_double(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eEni") == std::string::npos) s += ".0";
  return s;
}

std::vector<std::string> field_keys(const FieldTable& table) {
  std::vector<std::string> keys;
  keys.reserve(table.size());
  for (const Field& f : table) keys.emplace_back(f.info.key);
  return keys;
}

std::string closest_field_key(const FieldTable& table, const std::string& key) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const Field& f : table) {
    const std::string k = f.info.key;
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

namespace {

std::string read_text(const std::filesystem::path& path) {
  require_regular_file(path, "a TOML config file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open the config file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// load_toml_text; `skip_unknown`: keys the table does not hold are passed over.
void load_toml(const FieldTable& table,
               const std::string& text,
               const std::string& where,
               std::set<std::string>& set_keys,
               const OtherTomlKey& other,
               bool skip_unknown) {
  toml::table doc;
  try {
    doc = toml::parse(text, where);
  } catch (const toml::parse_error& e) {
    throw InputError(where + ":" + std::to_string(e.source().begin.line) + ": " +
                     std::string(e.description()));
  }
  auto place = [&](const toml::node& n) {
    return where + ":" + std::to_string(n.source().begin.line);
  };
  for (const auto& [k, v] : doc) {
    const std::string key(k.str());
    if (const toml::table* sub = v.as_table()) {
      for (const auto& [k2, v2] : *sub) {
        const std::string full = key + "." + std::string(k2.str());
        if (skip_unknown && find_field(table, full) == nullptr) continue;
        if (v2.is_table()) unknown_key(table, place(v2), full);
        set_from_node(table, full, v2, place(v2));
        set_keys.insert(full);
      }
    } else {
      if (find_field(table, key) == nullptr && other) {
        std::optional<std::string> s;
        if (auto str = v.value_exact<std::string>()) s = *str;
        if (other(key, s, place(v))) continue;
      }
      if (skip_unknown && find_field(table, key) == nullptr) continue;
      set_from_node(table, key, v, place(v));
      set_keys.insert(key);
    }
  }
}

}  // namespace

void load_toml_text(const FieldTable& table,
                    const std::string& text,
                    const std::string& where,
                    std::set<std::string>& set_keys,
                    const OtherTomlKey& other) {
  load_toml(table, text, where, set_keys, other, false);
}

void load_toml_file(const FieldTable& table,
                    const std::filesystem::path& path,
                    std::set<std::string>& set_keys,
                    const OtherTomlKey& other) {
  load_toml(table, read_text(path), path.string(), set_keys, other, false);
}

void load_known_toml_keys(const FieldTable& table,
                          const std::filesystem::path& path,
                          std::set<std::string>& set_keys) {
  load_toml(table, read_text(path), path.string(), set_keys, nullptr, true);
}

std::string apply_assignment(const FieldTable& table,
                             const std::string& assignment,
                             const std::string& what,
                             const std::string& example) {
  const auto eq = assignment.find('=');
  const std::string where = what + " " + assignment;
  if (eq == std::string::npos || eq == 0)
    throw InputError(where + ": expected key=value" +
                     (example.empty() ? std::string() : " (e.g. " + example + ")"));
  std::string key = assignment.substr(0, eq);
  std::string value = assignment.substr(eq + 1);
  auto trim = [](std::string& s) {
    s.erase(0, s.find_first_not_of(" \t"));
    s.erase(s.find_last_not_of(" \t") + 1);
  };
  trim(key);
  trim(value);
  const Field* field = find_field(table, key);
  if (field == nullptr) unknown_key(table, what, key);
  const FieldInfo& info = field->info;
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
      field->ref);
  return key;
}

std::string flat_toml(const FieldTable& table) {
  std::ostringstream out;
  for (const Field& f : table)
    out << f.info.key << " = " << value_text(f.ref) << "  # [" << f.info.unit << "] "
        << f.info.meaning << "\n";
  return out.str();
}

std::string sectioned_toml(const FieldTable& table) {
  std::ostringstream out;
  std::string section;
  for (const Field& f : table) {
    const std::string key = f.info.key;
    const auto dot = key.find('.');
    const std::string sec = dot == std::string::npos ? "" : key.substr(0, dot);
    const std::string name = dot == std::string::npos ? key : key.substr(dot + 1);
    if (sec != section) {
      out << "\n[" << sec << "]\n";
      section = sec;
    }
    out << name << " = " << value_text(f.ref) << "  # [" << f.info.unit << "] " << f.info.meaning
        << "\n";
  }
  return out.str();
}

}  // namespace fingering::core
