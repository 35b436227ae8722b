# particles: readers and writers of particle snapshots and contacts (LIGGGHTS text dumps, the
# toolkit's HDF5 snapshot files), and the checks analyses run on them.
add_library(fingering_particles
  src/line_reader.cpp
  src/dump_header.cpp
  src/dump_custom.cpp
  src/dump_custom_plan.cpp
  src/dump_local.cpp
  src/format.cpp
  src/checks.cpp
  src/hdf5_writer.cpp
  src/hdf5_reader.cpp
  src/snapshot_source.cpp
  src/snapshot_sink.cpp)
add_library(fingering::particles ALIAS fingering_particles)
target_include_directories(fingering_particles
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE src)
target_compile_features(fingering_particles PUBLIC cxx_std_20)
# Eigen is public (Snapshot holds Eigen vectors); HDF5 stays private (the lib/h5 layer); zlib and
# zstd decompress dumps (line_reader.cpp).
target_link_libraries(fingering_particles PUBLIC fingering::core Eigen3::Eigen PRIVATE fingering::h5
  ZLIB::ZLIB PkgConfig::ZSTD)
fingering_set_warnings(fingering_particles)

fingering_module_tests(particles HDF5::HDF5 ZLIB::ZLIB PkgConfig::ZSTD)
if(TARGET fingering_particles_tests)
  # The number-parser tests reach into the private header src/line_reader.hpp.
  target_include_directories(fingering_particles_tests PRIVATE src)
endif()

# Parse-rate benchmark: built with the module, never run by ctest.
#   build/<dir>/lib/particles/fingering_particles_bench_parse_dump [--mb 100] [--file dump.txt]
add_executable(fingering_particles_bench_parse_dump bench/parse_dump.cpp)
target_link_libraries(fingering_particles_bench_parse_dump PRIVATE fingering::particles)
fingering_set_warnings(fingering_particles_bench_parse_dump)
