# dem: the particle engine of `fingering simulate` (Hertz-Mindlin DEM as LIGGGHTS 3.8's
# `hertz tangential history`): state, contact law, neighbour lists, walls, insertion, the
# integrator and the engine's own save/restore. It knows no config, gas or run folder: lib/simulate
# drives it. docs/generator.md.
add_library(fingering_dem
  src/state.cpp
  src/contact_law.cpp
  src/walls.cpp
  src/neighbor.cpp
  src/insertion.cpp
  src/engine.cpp
  src/engine_forces.cpp
  src/engine_output.cpp
  src/engine_save.cpp
  src/settings.cpp
  src/contact_simd.cpp)
add_library(fingering::dem ALIAS fingering_dem)
target_include_directories(fingering_dem PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(fingering_dem PUBLIC cxx_std_20)
# particles for its value types (Snapshot, Contacts in engine.hpp).
target_link_libraries(fingering_dem
  PUBLIC fingering::core fingering::particles
  PRIVATE OpenMP::OpenMP_CXX)
fingering_set_warnings(fingering_dem)

fingering_module_tests(dem OpenMP::OpenMP_CXX)
# The contact loop's square roots: without errno (never set for these arguments, and sqrt is
# correctly rounded either way, so results are unchanged) std::sqrt is one instruction with no
# call on a cold path, which otherwise clobbers every vector register and made the loop spill
# (docs/performance.md).
# Clang (the fuzz build, with sanitizers) may leave an `omp simd` loop scalar and says so with
# -Wpass-failed, an error under -Werror: the loops are still correct, only slower there.
set_source_files_properties(src/engine.cpp src/engine_forces.cpp src/engine_output.cpp
  PROPERTIES COMPILE_OPTIONS
  "-fno-math-errno;$<$<CXX_COMPILER_ID:Clang>:-Wno-pass-failed>")
# The vector contact loops must round as the portable scalar loop does: no a*b+c contracted into
# a fused multiply-add (AVX-512F has them), so that their results are bit for bit the same.
set_source_files_properties(src/contact_simd.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off")
