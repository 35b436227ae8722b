// The DEM stepping loop alone, for load-independent profiles (valgrind --tool=callgrind; the
// `fingering` executable cannot run under valgrind 3.19 here: a library it links uses rdtscp).
//   fingering_dem_step_bench CONFIG.toml SETTLED.h5 STEPS
//   [auto|portable|avx2|avx2fma|avx2x4|avx512x8]
// Reads the config and the initial particles as `fingering simulate --initial` does, primes the
// engine, runs STEPS steps and prints particle-steps/s, the list builds, the build of the
// contact loop (the last argument picks it; default auto) and a checksum of the final state (to
// compare builds: equal checksums, bit-identical states).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fingering/dem/engine.hpp"
#include "fingering/simulate/checkpoint.hpp"
#include "fingering/simulate/config.hpp"
#include "fingering/simulate/initial.hpp"
#include "fingering/simulate/setup.hpp"

int main(int argc, char** argv) {
  using namespace fingering::dem;
  using namespace fingering::simulate;
  const std::string isa_name = argc == 5 ? argv[4] : "auto";
  ContactIsa isa = ContactIsa::kAuto;
  if (isa_name == "portable") isa = ContactIsa::kPortable;
  if (isa_name == "avx2") isa = ContactIsa::kAvx2;
  if (isa_name == "avx2fma") isa = ContactIsa::kAvx2Fma;
  if (isa_name == "avx2x4") isa = ContactIsa::kAvx2x4;
  if (isa_name == "avx512x8") isa = ContactIsa::kAvx512x8;
  if ((argc != 4 && argc != 5) || (isa == ContactIsa::kAuto && isa_name != "auto")) {
    std::fprintf(
        stderr,
        "usage: %s CONFIG.toml SETTLED.h5 STEPS [auto|portable|avx2|avx2fma|avx2x4|avx512x8]\n",
        argv[0]);
    return 2;
  }
  Config c = preset_config("small");
  load_toml_file(c, argv[1]);
  InitialState initial = read_initial(argv[2], c);
  initial.box.apply(c);
  ParticleState s = std::move(initial.particles);
  const long steps = std::atol(argv[3]);
  EngineParams p = engine_params(c, c.dt_s);
  p.contact_isa = isa;
  Engine e(p, std::move(s));
  e.prime();
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) e.step(false);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double n = static_cast<double>(e.state().size());
  const ParticleState& st = e.state();
  std::uint64_t sum = 1469598103934665603ull;
  for (const auto* v : {&st.x, &st.y, &st.z, &st.vx, &st.vy, &st.vz, &st.wx, &st.wy, &st.wz})
    sum = fnv1a64(v->data(), v->size() * sizeof(double), sum);
  std::printf(
      "%zu particles, %ld steps, %.3g particle-steps/s, %lld list builds, %zu bytes/particle, "
      "contact loop %s, state checksum %016llx\n",
      e.state().size(),
      steps,
      n * static_cast<double>(steps) / secs,
      static_cast<long long>(e.lists().builds),
      e.bytes() / e.state().size(),
      contact_isa_name(e.contact_isa()),
      static_cast<unsigned long long>(sum));
  return 0;
}
