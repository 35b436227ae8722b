# Coarse-graining of particle snapshots into continuum fields (docs/coarse-graining.md).
add_library(fingering_coarsegrain src/kernel.cpp src/grid.cpp src/prepare.cpp src/accumulate.cpp
  src/fields.cpp src/average.cpp src/analysis.cpp)
add_library(fingering::coarsegrain ALIAS fingering_coarsegrain)
target_include_directories(fingering_coarsegrain
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> PRIVATE src)
target_compile_features(fingering_coarsegrain PUBLIC cxx_std_20)
# Eigen and the particle value types are PUBLIC: they are in the headers.
target_link_libraries(fingering_coarsegrain
  PUBLIC fingering::core fingering::particles Eigen3::Eigen)
fingering_set_warnings(fingering_coarsegrain)

fingering_module_tests(coarsegrain)
if(TARGET fingering_coarsegrain_tests)
  # tests/kernel_table_test.cpp checks the private kernel tables (src/kernel_impl.hpp).
  target_include_directories(fingering_coarsegrain_tests PRIVATE src)
endif()
