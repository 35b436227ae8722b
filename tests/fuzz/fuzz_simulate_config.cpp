// libFuzzer target: a TOML config as `fingering simulate --config FILE --print-config` checks it
// (issue 23): simulate::load_toml_text over the small preset, then simulate::check_fresh_run, the
// checks a fresh run makes before its folder exists (ranges, the bed's and the neighbour lists'
// memory, the time step and the container's motion, the gas and its grid, every step count).
// Only InputError may come out: a std::bad_alloc, an assertion or a UBSan report (a count cast
// from a huge double) is a finding. dem_config covers the reader alone and its round trip.
//
// Beyond "no crash", what an accepted config must satisfy (an abort otherwise, so libFuzzer keeps
// the input): a finite time step > 0, and a run of at most 2^53 steps (check_step_counts).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fingering/core/error.hpp"
#include "fingering/simulate/config.hpp"
#include "fingering/simulate/run.hpp"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_simulate_config: %s\n%s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Config files are a few kB; longer inputs only slow the search down.
  if (size > 16384) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  namespace sim = fingering::simulate;
  sim::Config c = sim::preset_config("small");
  try {
    sim::load_toml_text(c, text, "fuzz.toml");
  } catch (const fingering::InputError&) {
    return 0;
  }
  sim::RunOptions o;  // no --initial: the poured run's checks, as --print-config alone
  o.quiet = true;
  try {
    const sim::CheckedRun r = sim::check_fresh_run(c, o);
    if (!(std::isfinite(r.dt) && r.dt > 0.0)) fail("an accepted config has no time step", text);
    if (!(r.config.run.duration_s / r.dt <= 9007199254740992.0))
      fail("an accepted config has more steps than fit", text);
  } catch (const fingering::InputError&) {
  }
  return 0;
}
