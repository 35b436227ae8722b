# Coarse-graining of particle snapshots into continuum fields (docs/coarse-graining.md).
add_library(fingering_coarsegrain src/kernel.cpp src/coarse_grain.cpp src/average.cpp src/analysis.cpp)
add_library(fingering::coarsegrain ALIAS fingering_coarsegrain)
target_include_directories(fingering_coarsegrain
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> PRIVATE src)
target_compile_features(fingering_coarsegrain PUBLIC cxx_std_20)
# Eigen is PUBLIC: its types are in the headers. The particle value types come from
# fingering::particles; while that target does not exist yet, only its header is needed.
target_link_libraries(fingering_coarsegrain PUBLIC fingering::core Eigen3::Eigen PRIVATE Threads::Threads)
if(TARGET fingering::particles)
  target_link_libraries(fingering_coarsegrain PUBLIC fingering::particles)
else()
  target_include_directories(fingering_coarsegrain
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib/particles/include>)
endif()
fingering_set_warnings(fingering_coarsegrain)

fingering_module_tests(coarsegrain)
if(TARGET fingering_coarsegrain_tests)
  # tests/kernel_table_test.cpp checks the private kernel tables (src/kernel_impl.hpp).
  target_include_directories(fingering_coarsegrain_tests PRIVATE src)
endif()
if(TARGET fingering_coarsegrain_tests AND TARGET fingering::particles)
  # tests/liggghts_sample_test.cpp reads data_samples/liggghts with the particles readers.
  target_compile_definitions(fingering_coarsegrain_tests PRIVATE FINGERING_COARSEGRAIN_WITH_READERS=1)
endif()

# Speed check against bench/coarsegrain_numpy.py: built with the project, never run by ctest.
add_executable(fingering_coarsegrain_bench ${PROJECT_SOURCE_DIR}/bench/coarsegrain_bench.cpp)
target_link_libraries(fingering_coarsegrain_bench PRIVATE fingering::coarsegrain)
fingering_set_warnings(fingering_coarsegrain_bench)
