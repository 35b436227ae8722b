// fingering: Rayleigh-Taylor-like fingering in binary granular beds.
//
// Sample runs:
//   fingering theory viscosity --lambda-mm 66.7
//   fingering theory dispersion --model eq8 --eta 1.98 --k-range-per-mm 0.005:0.1:20 --json
//   fingering images data_samples/frames --px-per-mm 2 --fps 50 --out r.h5 --summary s.json
//   fingering dumps data_samples/liggghts/dump.*.txt --out d.h5 --summary d.json
//   fingering report r.h5 d.h5 --out report/
//   fingering help dumps
//
// Exit codes: 0 success, 2 bad input (flag, file or line named on stderr), 1 internal error.
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fingering/core/error.hpp"
#include "fingering/core/parse.hpp"
#include "fingering/core/version.hpp"
#include "help_format.hpp"

int main(int argc, char** argv) {
  using namespace fingering;
  // Past a file-size limit (ulimit -f) the kernel's default SIGXFSZ kills us mid-write; ignored,
  // write() fails with EFBIG instead and the writer reports it in one line (exit 2).
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"fingering: Rayleigh-Taylor-like fingering in binary granular beds", "fingering"};
  // Before the subcommands: they take the formatter (NUMBER, choices as words) from here.
  app.formatter(app::make_help_formatter());
  app.set_version_flag("--version", kVersion);
  app.require_subcommand(1);
  app::Runner run;
  const std::vector<std::string> args(argv, argv + argc);
  // Subcommands (one line each; each lives in cmd_<name>.cpp).
  app::register_synth(app, run);
  app::register_theory(app, run);
  app::register_images(app, run, args);
  app::register_dumps(app, run, args);
  app::register_report(app, run);
  app::register_ensemble(app, run, args);
  app::register_simulate(app, run);
  app::register_fluidisation(*app.get_subcommand("simulate"), run, args);
  app::register_render(app, run, args);
  app::register_help(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line naming the flag; a mistyped flag or subcommand named with the nearest one (it is
    // the cause even where CLI11 first reports a required flag missing); usage is one --help
    // away.
    const std::string unknown = app::unknown_argument(app, args);
    std::fprintf(stderr,
                 "fingering: error: %s (see --help)\n",
                 one_line(unknown.empty() ? e.what() : unknown).c_str());
    return 2;
  } catch (const InputError& e) {
    // One line whatever user text the message quotes (a newline in a --set value or a TOML key).
    std::fprintf(stderr, "fingering: error: %s\n", one_line(e.what()).c_str());
    return 2;
  }
  try {
    return run ? run() : 2;
  } catch (const InputError& e) {
    // One line whatever user text the message quotes (a newline in a --set value or a TOML key).
    std::fprintf(stderr, "fingering: error: %s\n", one_line(e.what()).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fingering: internal error: %s\n", one_line(e.what()).c_str());
    return 1;
  }
}
