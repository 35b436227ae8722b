#include "fingering/particles/format.hpp"

#include <array>
#include <cstring>
#include <fstream>
#include <string>

#include "fingering/core/error.hpp"
#include "line_reader.hpp"

namespace fingering::particles {

ParticleFormat detect_format(const std::filesystem::path& path) {
  const std::string p = path.string();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(p + ": is a folder, expected a file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(p + ": cannot open");

  // HDF5 signature: at 0 or after a user block of 512 * 2^k bytes.
  static constexpr std::array<unsigned char, 8> kSignature = {
      0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  const auto size = std::filesystem::file_size(path, ec);
  for (std::uintmax_t offset = 0; !ec && offset + 8 <= size;
       offset = offset == 0 ? 512 : offset * 2) {
    std::array<char, 8> head{};
    f.seekg(static_cast<std::streamoff>(offset));
    if (!f.read(head.data(), 8)) break;
    if (std::memcmp(head.data(), kSignature.data(), 8) == 0) return ParticleFormat::kHdf5;
  }

  // Text, plain or compressed (gzip, zstd: by their magic bytes): scan the first header (within
  // 64 KiB of the content) for the item that tells the two dumps apart.
  f.close();
  const std::string head = detail::read_prefix(path, 64 * 1024);
  std::string_view rest(head);
  bool saw_item = false;
  while (!rest.empty()) {
    const auto nl = rest.find('\n');
    const std::string_view t = detail::trim(rest.substr(0, nl));
    rest = nl == std::string_view::npos ? std::string_view() : rest.substr(nl + 1);
    if (t.empty()) continue;
    if (!t.starts_with("ITEM:")) {
      if (!saw_item) break;
      continue;
    }
    saw_item = true;
    if (t.find("NUMBER OF ATOMS") != std::string_view::npos || t.starts_with("ITEM: ATOMS")) {
      return ParticleFormat::kDumpCustom;
    }
    if (t.find("NUMBER OF ENTRIES") != std::string_view::npos || t.starts_with("ITEM: ENTRIES")) {
      return ParticleFormat::kDumpLocal;
    }
  }
  const std::string_view packed = detail::compression_name(detail::compression_of(path));
  throw InputError(p +
                   ": not a particle file (expected a LIGGGHTS/LAMMPS text dump starting with "
                   "'ITEM: TIMESTEP' (plain, gzip or zstd), or an HDF5 snapshot file" +
                   (packed.empty() ? std::string(")")
                                   : "; this is " + std::string(packed) +
                                         "-compressed, but the content is not a dump)"));
}

ParticleFormat parse_particle_format(std::string_view name, std::string_view flag) {
  // The CLI offers the enum's own spellings (dump_custom, dump_local); accept those and the
  // short and dashed forms.
  if (name == "custom" || name == "dump-custom" || name == "dump_custom") {
    return ParticleFormat::kDumpCustom;
  }
  if (name == "local" || name == "dump-local" || name == "dump_local") {
    return ParticleFormat::kDumpLocal;
  }
  if (name == "hdf5" || name == "h5") return ParticleFormat::kHdf5;
  throw InputError(std::string(flag) +
                   ": expected dump_custom, dump_local or hdf5 (or custom, local), got '" +
                   std::string(name) + "'");
}

std::string_view format_name(ParticleFormat format) {
  switch (format) {
    case ParticleFormat::kDumpCustom:
      return "custom";
    case ParticleFormat::kDumpLocal:
      return "local";
    case ParticleFormat::kHdf5:
      return "hdf5";
  }
  return "unknown";
}

}  // namespace fingering::particles
