#pragma once
// How the executable talks about its own flags, for every subcommand at once: a CLI11 formatter
// that shows a number flag as NUMBER (not TEXT), a choice flag as its words ({bright,dark}, not
// CLI11's "ENUM:value in {bright->0,dark->1}"), files as FILE or PATH; "did you mean" for an
// unknown flag or subcommand; and `fingering help [subcommand...]`.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"

namespace fingering::app {

/// The formatter; set it on the top-level app before any subcommand is added (subcommands take
/// their parent's formatter when they are made).
std::shared_ptr<CLI::Formatter> make_help_formatter();

/// What `opt` shows after its name in --help: NUMBER, INT, FILE, PATH, {a,b,c}, TEXT, ...
std::string option_label(const CLI::Option& opt);

/// Optimal string alignment distance (Levenshtein with adjacent transpositions).
std::size_t edit_distance(const std::string& a, const std::string& b);

/// The candidate closest to `word` if it is close enough to be a typo of it, else "".
std::string closest(const std::string& word, const std::vector<std::string>& candidates);

/// For a failed parse of `args` (argv): the first argument that is no flag of the subcommand it
/// was given to ("images: unknown flag '--fsp' (did you mean '--fps'?)"), or no subcommand where
/// one was expected ("unknown subcommand 'imgaes' (did you mean 'images'?)"); "" when every
/// argument is known (then CLI11's own message says what is wrong). An unknown flag is named
/// even when CLI11 reports something else first (a required flag missing: the typo is why).
std::string unknown_argument(const CLI::App& app, const std::vector<std::string>& args);

/// `fingering help [subcommand...]`: the help of the app or of that subcommand on stdout
/// (exit 0); an unknown name is an InputError with a suggestion.
void register_help(CLI::App& app, Runner& run);

}  // namespace fingering::app
