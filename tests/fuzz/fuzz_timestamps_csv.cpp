// libFuzzer target: the frame timestamps CSV (imaging::FrameClock::from_csv). Only InputError
// may come out; a clock that was built must answer time_s and require_frames.
#include <cstdint>

#include "fingering/core/error.hpp"
#include "fingering/imaging/frame_source.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static fingering::fuzz::ScratchFile scratch("timestamps.csv");
  const auto& path = scratch.write(data, size);
  try {
    const auto clock = fingering::imaging::FrameClock::from_csv(path);
    (void)clock.time_s(0);
    (void)clock.time_s(clock.count() - 1);
    clock.require_frames(clock.count());
    (void)clock.time_s(clock.count());  // one past the end: InputError
  } catch (const fingering::InputError&) {
  }
  return 0;
}
