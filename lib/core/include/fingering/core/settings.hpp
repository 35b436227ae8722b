#pragma once
// Settings tables: a module declares the keys of its own settings struct once, beside the
// struct, as a function `for_each_field(T&, F&&)` that calls f(FieldInfo, FieldRef) per key
// (name, unit, meaning, allowed range, and where the value lives). What reads and writes
// settings works on such a table, whatever module owns it: TOML files and text (toml++), one
// "key=value" assignment (a command line's override), the closest known key of a typo, and the
// table printed back as TOML that loads again to the same values.
//
// Keys are "section.name" (a TOML table and its key) or a bare name (the file's top level).
// Unknown keys, wrong types and values out of range are InputError naming the place (file:line,
// or the assignment) and the key; for an unknown key also the closest known one.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

namespace fingering::core {

struct FieldInfo {
  const char* key;
  const char* unit;
  const char* meaning;
  double lo = -std::numeric_limits<double>::infinity();  ///< allowed range (numbers)
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  ///< lo itself excluded
};

/// Where a key's value lives (integers are range-checked as doubles before they are stored).
using FieldRef = std::variant<double*, std::int64_t*, int*, bool*>;

struct Field {
  FieldInfo info;
  FieldRef ref;
};
/// A settings struct's keys in their declared order, pointing into that struct.
using FieldTable = std::vector<Field>;

/// The table of `settings`, whose module declares `for_each_field(T&, F&&)` (found by ADL).
template <class T>
FieldTable field_table(T& settings) {
  FieldTable t;
  for_each_field(settings, [&](const FieldInfo& i, FieldRef r) { t.push_back(Field{i, r}); });
  return t;
}

/// The table's key names, in order.
std::vector<std::string> field_keys(const FieldTable& table);
/// The key of the table closest to `key` (edit distance; a key missing its section compares
/// with the part after the dot), for messages.
std::string closest_field_key(const FieldTable& table, const std::string& key);

/// A top-level TOML key the table does not hold (e.g. a preset name): its string value (empty
/// when it is no string) and its place "file:line". Returns false where the key is unknown.
using OtherTomlKey = std::function<bool(
    const std::string& key, const std::optional<std::string>& value, const std::string& where)>;

/// Sets the table's values from TOML text (`where` names it in messages: "<where>:<line>: ...")
/// and adds each key it sets to `set_keys`.
void load_toml_text(const FieldTable& table,
                    const std::string& text,
                    const std::string& where,
                    std::set<std::string>& set_keys,
                    const OtherTomlKey& other = nullptr);
/// The same from a file.
void load_toml_file(const FieldTable& table,
                    const std::filesystem::path& path,
                    std::set<std::string>& set_keys,
                    const OtherTomlKey& other = nullptr);
/// Only the keys the table holds from a TOML file whose other keys belong to other owners (a
/// tool that reads its part of a whole config).
void load_known_toml_keys(const FieldTable& table,
                          const std::filesystem::path& path,
                          std::set<std::string>& set_keys);
/// Applies "key=value" (numbers, true/false); `what` names its origin in messages ("<what>
/// <assignment>: ..."; `example`, e.g. "contact.friction=0.1", shows the form). Returns the key.
std::string apply_assignment(const FieldTable& table,
                             const std::string& assignment,
                             const std::string& what,
                             const std::string& example = "");

/// One line per key, valid TOML with dotted keys: "key = value  # [unit] meaning".
std::string flat_toml(const FieldTable& table);
/// The keys under their [section] headers (top-level keys first), each line
/// "name = value  # [unit] meaning".
std::string sectioned_toml(const FieldTable& table);
/// A double as TOML writes it: shortest round-trip digits, with ".0" where it would read as an
/// integer.
std::string toml_double(double v);

}  // namespace fingering::core
