#pragma once
// The tests' tiny run: a few hundred particles poured (two layers, 10 x 5 mm), settled for 200
// steps and vibrated for 300, a checkpoint and a snapshot every 100 steps (seconds per run).
#include <initializer_list>

#include "fingering/simulate/config.hpp"

namespace fingering::simulate::testing {

inline const char* const kTinyRun = R"(
duration_s = 0.003
dt_s = 1e-5
snapshot_interval_s = 0.001
checkpoint_interval_s = 0.001
log_interval_s = 0.001
seed = 4
threads = 1
[container]
width_m = 0.010
depth_m = 0.005
height_m = 0.04
[vibration]
amplitude_m = 0.0005
frequency_hz = 25.0
[light]
layer_height_m = 0.003
[heavy]
layer_height_m = 0.002
[insertion]
settle_time_s = 0.002
)";

/// The tiny run with `sets` applied as --set does ("key=value").
inline Config tiny_run(std::initializer_list<const char*> sets = {}) {
  Config c;
  load_toml_text(c, kTinyRun, "tiny.toml");
  for (const char* s : sets) apply_set(c, s);
  return c;
}

}  // namespace fingering::simulate::testing
