// libFuzzer target: the LIGGGHTS `dump local` reader, with the layouts of data_samples/liggghts
// (pair: "pos id force", 12 columns; wall: the compute's defaults, 25 columns). The first
// snapshot's column count picks nothing: both layouts read every input, as the CLI may be told
// either. Only InputError may come out.
#include <cstdint>

#include "fingering/core/error.hpp"
#include "fingering/particles/dump_local.hpp"
#include "fuzz_input.hpp"

namespace {

void read_all(const std::filesystem::path& path,
              const fingering::particles::ContactLayout& layout) {
  try {
    fingering::particles::DumpLocalOptions options;
    options.layout = layout;
    options.block_bytes = 4096;
    fingering::particles::DumpLocalReader reader(path, options);
    fingering::particles::Contacts c;
    while (reader.next(c)) {
    }
  } catch (const fingering::InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using fingering::particles::ContactKind;
  using fingering::particles::ContactLayout;
  static fingering::fuzz::ScratchFile scratch("dump.local");
  static const ContactLayout pair =
      ContactLayout::from_keywords("pos id force", ContactKind::kPair);
  static const ContactLayout wall = ContactLayout::from_keywords("", ContactKind::kWall);
  const auto& path = scratch.write(data, size);
  read_all(path, pair);
  read_all(path, wall);
  return 0;
}
