#pragma once
// Subcommand registration. Each register_* adds its subcommand to `app` and, when the user picks
// it, stores the work to run in `run` (parsing first, work after, so errors in flags never leave
// partial output). Runners return the process exit code.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace fingering::app {

using Runner = std::function<int()>;

void register_theory(CLI::App& app, Runner& run);
// The front ends that write results files also get argv, which they record in the file.
void register_images(CLI::App& app, Runner& run, const std::vector<std::string>& argv);
void register_dumps(CLI::App& app, Runner& run, const std::vector<std::string>& argv);
void register_synth(CLI::App& app, Runner& run);
void register_report(CLI::App& app, Runner& run);
/// Replicate results files combined; records argv in the ensemble JSON.
void register_ensemble(CLI::App& app, Runner& run, const std::vector<std::string>& argv);
void register_simulate(CLI::App& app, Runner& run);
/// `simulate fluidisation`, under the simulate subcommand.
void register_fluidisation(CLI::App& simulate, Runner& run, const std::vector<std::string>& argv);
// Records argv in the frame folder it writes (render.json).
void register_render(CLI::App& app, Runner& run, const std::vector<std::string>& argv);

}  // namespace fingering::app
