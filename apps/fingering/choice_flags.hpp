#pragma once
// Choice flags (--basis, --threshold, --rule, ...): one table per enum. CLI11 turns the text into
// the enum (case-insensitive, an unknown word is a one-line error listing the choices), and
// name_of() turns the enum back into the same word for the provenance in results.h5.
#include <CLI/CLI.hpp>
#include <map>
#include <string>

#include "fingering/core/progress.hpp"

namespace fingering::app {

template <typename Enum>
using Choices = std::map<std::string, Enum>;

template <typename Enum>
std::string name_of(const Choices<Enum>& names, Enum value) {
  for (const auto& [name, v] : names) {
    if (v == value) return name;
  }
  return "?";  // unreachable: every enum value has a name in its table
}

/// Adds `flag` whose words are the keys of `names`; the default shown is the current value.
template <typename Enum>
CLI::Option* add_choice(CLI::App& cmd,
                        const std::string& flag,
                        Enum& value,
                        const Choices<Enum>& names,
                        const std::string& help) {
  return cmd.add_option(flag, value, help)
      ->transform(CLI::CheckedTransformer(names, CLI::ignore_case))
      ->default_str(name_of(names, value));
}

/// --progress auto|bar|lines|none (auto: a bar on a terminal, lines in a batch job); the
/// command then draws with Progress(label, total, Progress::resolve(mode, quiet)).
inline CLI::Option* add_progress_flag(CLI::App& cmd, ProgressMode& mode) {
  static const Choices<ProgressMode> kNames{{"auto", ProgressMode::kAuto},
                                            {"bar", ProgressMode::kBar},
                                            {"lines", ProgressMode::kLines},
                                            {"none", ProgressMode::kNone}};
  return add_choice(cmd,
                    "--progress",
                    mode,
                    kNames,
                    "auto (a bar on a terminal, a line every 10 s in a batch job), bar, lines "
                    "or none");
}

}  // namespace fingering::app
