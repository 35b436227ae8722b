#pragma once
// Which reader a particle file needs: LIGGGHTS text `dump custom` (particles), text `dump local`
// (contacts), or the toolkit's HDF5 snapshot file. detect_format() looks at the content, not the
// name: the HDF5 signature (at offset 0, 512, 1024, ...), else the header items of the first
// text snapshot. The CLI's --format override maps through parse_particle_format().
#include <filesystem>
#include <string_view>

namespace fingering::particles {

enum class ParticleFormat { kDumpCustom, kDumpLocal, kHdf5 };

/// Throws InputError("<path>: ...") if the file cannot be read or is none of the three.
ParticleFormat detect_format(const std::filesystem::path& path);

/// "dump_custom" | "dump_local" | "hdf5" (what the CLI's --format offers; also "custom", "local",
/// "dump-custom", "dump-local", "h5"); InputError naming `flag` otherwise.
ParticleFormat parse_particle_format(std::string_view name, std::string_view flag);

/// "custom", "local" or "hdf5".
std::string_view format_name(ParticleFormat format);

}  // namespace fingering::particles
