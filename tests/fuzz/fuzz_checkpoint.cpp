// libFuzzer target: the run's checkpoint reader (simulate::load_checkpoint: the header,
// dem::Engine::restore, the gas coupling's section) as `fingering simulate --resume` calls it.
// Only InputError may come out.
//
// The checksum is recomputed here: the input is the checkpoint without its last 8 bytes, which
// the harness appends (the FNV-1a 64 of the rest), so the fuzzer reaches the parser instead of
// stopping at the checksum - as anyone crafting a checkpoint can (issue 23 #1). The first input
// byte chooses the run the checkpoint is loaded into: odd, a gas run (the gas section is read);
// even, a DEM-only run. The seeds (tests/fuzz/corpus/checkpoint/) are real checkpoints of the
// two runs configured below, made with `fingering simulate` (see that folder's README).
//
// Beyond "no crash", a checkpoint that loads must give the engine lists its loops can index
// (offsets from 0, never decreasing, ending at the list's size; partners after the particle and
// in range), and one step of the loaded engine must not crash (an abort otherwise, so libFuzzer
// keeps the input).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "fingering/core/error.hpp"
#include "fingering/simulate/checkpoint.hpp"
#include "fingering/simulate/config.hpp"
#include "fingering/simulate/gas_coupling.hpp"
#include "fingering/simulate/setup.hpp"
#include "fuzz_input.hpp"

namespace {

namespace sim = fingering::simulate;

// The seeds' runs: a tiny poured bed (tests/fuzz/corpus/checkpoint/README.md).
const char* const kConfig = R"(
duration_s = 0.002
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
[light]
layer_height_m = 0.0015
[heavy]
layer_height_m = 0.001
[insertion]
settle_time_s = 0.001
[gas]
inlet_velocity_m_per_s = 1.1
)";

// As `fingering simulate --config fuzz.toml --set gas.enabled=...` makes it (on the small preset).
sim::Config config(bool gas) {
  sim::Config c = sim::preset_config("small");
  sim::load_toml_text(c, kConfig, "fuzz.toml");
  sim::apply_set(c, gas ? "gas.enabled=true" : "gas.enabled=false");
  return c;
}

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_checkpoint: a loaded checkpoint %s\n", what);
  std::abort();
}

void check_lists(const fingering::dem::Engine& e) {
  const auto& l = e.lists();
  const std::size_t n = e.state().size();
  if (l.pair_offset.size() != n + 1 || l.wall_offset.size() != n + 1 || l.pair_offset[0] != 0 ||
      l.wall_offset[0] != 0 || l.pair_offset[n] != l.pair_j.size() ||
      l.wall_offset[n] != l.wall_id.size())
    fail("has lists of the wrong size");
  for (std::size_t i = 0; i < n; ++i) {
    if (l.pair_offset[i + 1] < l.pair_offset[i] || l.wall_offset[i + 1] < l.wall_offset[i])
      fail("has a decreasing offset");
    for (std::size_t k = l.pair_offset[i]; k < l.pair_offset[i + 1]; ++k)
      if (l.pair_j[k] <= i || l.pair_j[k] >= n) fail("has a partner out of range");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The seeds are ~10-20 kB; much longer inputs only slow the search down.
  if (size < 1 || size > (1u << 17)) return 0;
  const bool gas = (data[0] & 1) != 0;
  std::string file(reinterpret_cast<const char*>(data + 1), size - 1);
  const std::uint64_t sum = sim::fnv1a64(file.data(), file.size());
  file.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  static fingering::fuzz::ScratchFile scratch("checkpoint.bin");
  const auto& path = scratch.write(reinterpret_cast<const std::uint8_t*>(file.data()), file.size());

  static const sim::Config dem_only = config(false), with_gas = config(true);
  const sim::Config& c = gas ? with_gas : dem_only;
  const double dt = 1e-5;
  fingering::dem::Engine e(sim::engine_params(c, dt), fingering::dem::ParticleState{});
  std::unique_ptr<sim::GasCoupling> coupling;
  if (gas) coupling = std::make_unique<sim::GasCoupling>(c, dt);
  try {
    sim::load_checkpoint(path, e, coupling.get());
  } catch (const fingering::InputError&) {
    return 0;
  }
  check_lists(e);
  // A loaded state is one the engine can step (its neighbour lists are rebuilt when the
  // particles moved: the lists' reference positions are the checkpoint's too).
  try {
    e.step();
  } catch (const fingering::InputError&) {
  }
  return 0;
}
