#pragma once
// What the writer and the reader of particles.h5 share (hdf5_writer.cpp, hdf5_reader.cpp):
// the root attribute that names the format. The layout itself: hdf5_snapshots.hpp.
namespace fingering::particles::detail {

inline constexpr const char* kFormat = "fingering-particles";

}  // namespace fingering::particles::detail
