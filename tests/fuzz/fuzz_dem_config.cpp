// libFuzzer target: the TOML config of `fingering simulate --config` (simulate::load_toml_text,
// then simulate::validate), the same path as load_toml_file after the read. Only InputError may
// come out.
//
// Beyond "no crash", what a config that was accepted must satisfy (an abort otherwise, so
// libFuzzer keeps the input):
// - every number finite: the engine sizes grids and loops from them (an inf duration or width
//   would run forever or ask for unbounded memory), and --set already refuses inf and nan;
// - the effective config.toml written for the run (to_toml) reads back to the same config, as
//   --resume relies on; so does the --print-config text (to_flat_toml).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fingering/core/error.hpp"
#include "fingering/simulate/config.hpp"

namespace {

bool all_finite(const fingering::simulate::Config& c) {
  // describe() prints every key's value; a non-finite double prints as inf or nan.
  const std::string text = fingering::simulate::describe(c);
  return text.find(" = inf") == std::string::npos && text.find(" = -inf") == std::string::npos &&
         text.find(" = nan") == std::string::npos && text.find(" = -nan") == std::string::npos;
}

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_dem_config: %s\n%s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Config files are a few kB; longer inputs only slow the search down.
  if (size > 16384) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  fingering::simulate::Config c;
  try {
    fingering::simulate::load_toml_text(c, text, "fuzz.toml");
  } catch (const fingering::InputError&) {
    return 0;
  }
  if (!all_finite(c)) fail("a non-finite value was accepted", fingering::simulate::describe(c));
  const std::string effective = fingering::simulate::to_toml(c);
  fingering::simulate::Config back = fingering::simulate::preset_config("paper");
  try {
    fingering::simulate::load_toml_text(back, effective, "config.toml");
  } catch (const fingering::InputError& e) {
    fail("the effective config does not read back", std::string(e.what()) + "\n" + effective);
  }
  if (fingering::simulate::to_toml(back) != effective) {
    fail("the effective config reads back different", effective);
  }
  const std::string printed = fingering::simulate::to_flat_toml(c);
  fingering::simulate::Config again = fingering::simulate::preset_config("small");
  try {
    fingering::simulate::load_toml_text(again, printed, "print-config.toml");
  } catch (const fingering::InputError& e) {
    fail("the printed config does not read back", std::string(e.what()) + "\n" + printed);
  }
  if (fingering::simulate::to_flat_toml(again) != printed) {
    fail("the printed config reads back different", printed);
  }
  try {
    fingering::simulate::validate(c);
  } catch (const fingering::InputError&) {
  }
  return 0;
}
