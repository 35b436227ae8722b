#pragma once
// A sweep of `fingering simulate` (the paper's friction and restitution sweeps): one normal run
// folder per value of one config key, DIR/<key>=<value>/. Every value's config is built and
// checked, and written as its folder's config.toml, before any run starts; DIR/sweep.txt lists
// the key and the values, so that a killed sweep continues: complete runs (particles.h5) are
// kept, killed ones resumed from their checkpoint, the others run afresh from their config.toml.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "fingering/simulate/config.hpp"
#include "fingering/simulate/run.hpp"

namespace fingering::simulate {

struct Sweep {
  std::string key;
  std::vector<std::string> values;
  std::filesystem::path folder(const std::filesystem::path& dir, const std::string& v) const {
    return dir / (key + "=" + v);
  }
};

/// "key=v1,v2,..." (two values at least, each usable as a folder name, none twice); InputError
/// naming `what` otherwise.
Sweep parse_sweep(const std::string& text, const std::string& what = "sweep");

/// Checks every value's config (`base` with key = value; InputError naming `what`), then makes
/// DIR/<key>=<value>/config.toml and DIR/sweep.txt. An existing DIR needs `options.force`, which
/// also starts every run of the sweep afresh. Nothing is written when a check fails.
void prepare_sweep(const Config& base,
                   const Sweep& sweep,
                   const std::filesystem::path& dir,
                   const RunOptions& options,
                   const std::string& what = "sweep");

struct SweepSummary {
  std::string key;
  std::size_t values = 0;
  std::size_t already_complete = 0;  ///< runs that had their particles.h5 before this call
};

/// Runs (or resumes) the runs of the sweep folder DIR that are not complete, in the order of
/// DIR/sweep.txt (InputError naming `options.names.resume` when it is not a sweep list).
/// options.out_dir is set per run, and a run's messages name it "<what> <key>=<value>"; a line
/// per run on stderr unless options.quiet.
SweepSummary run_sweep(const std::filesystem::path& dir,
                       RunOptions options,
                       const std::string& what = "sweep");

}  // namespace fingering::simulate
