// The DEM stepping loop alone, for load-independent profiles (valgrind --tool=callgrind; the
// `fingering` executable cannot run under valgrind 3.19 here: a library it links uses rdtscp).
//   fingering_dem_step_bench CONFIG.toml SETTLED.h5 STEPS
// Reads the config and the initial particles as `fingering simulate --initial` does, primes the
// engine, runs STEPS steps and prints particle-steps/s and the list builds.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fingering/dem/config.hpp"
#include "fingering/dem/engine.hpp"
#include "fingering/dem/run.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s CONFIG.toml SETTLED.h5 STEPS\n", argv[0]);
    return 2;
  }
  using namespace fingering::dem;
  Config c = preset_config("small");
  load_toml_file(c, argv[1]);
  ParticleState s = read_initial(argv[2], c);
  const long steps = std::atol(argv[3]);
  Engine e(engine_params(c, c.dt_s), std::move(s));
  e.prime();
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) e.step(false);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double n = static_cast<double>(e.state().size());
  std::printf(
      "%zu particles, %ld steps, %.3g particle-steps/s, %lld list builds, %zu bytes/particle\n",
      e.state().size(),
      steps,
      n * static_cast<double>(steps) / secs,
      static_cast<long long>(e.lists().builds),
      e.bytes() / e.state().size());
  return 0;
}
