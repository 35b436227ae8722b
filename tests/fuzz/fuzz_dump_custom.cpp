// libFuzzer target: the LIGGGHTS `dump custom` reader. Bad input must end in InputError; any
// other exception (a FINGERING_ASSERT, std::bad_alloc, ...) escapes and libFuzzer reports it, as
// it does ASan/UBSan findings.
#include <cstdint>

#include "fingering/core/error.hpp"
#include "fingering/particles/dump_custom.hpp"
#include "fingering/particles/format.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static fingering::fuzz::ScratchFile scratch("dump_custom.txt");
  const auto& path = scratch.write(data, size);
  try {
    (void)fingering::particles::detect_format(path);
  } catch (const fingering::InputError&) {
  }
  try {
    fingering::particles::DumpCustomOptions options;
    options.timestep_s = 1e-5;
    options.block_bytes = 4096;  // the smallest block: inputs cross block boundaries often
    fingering::particles::DumpCustomReader reader(path, options);
    fingering::particles::Snapshot s;
    while (reader.next(s)) {
    }
  } catch (const fingering::InputError&) {
  }
  return 0;
}
