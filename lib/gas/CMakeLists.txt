# gas: the locally averaged incompressible gas of the CFD-DEM generator (docs/gas.md). Knows
# nothing of particles or contacts: void fraction, drag coefficient and explicit force fields come in.
add_library(fingering_gas src/grid.cpp src/options.cpp src/solver.cpp src/momentum.cpp)
add_library(fingering::gas ALIAS fingering_gas)
target_include_directories(fingering_gas
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> PRIVATE src)
target_compile_features(fingering_gas PUBLIC cxx_std_20)
# Eigen is PUBLIC: fields are Eigen arrays in the headers; the sparse solver is used in solver.cpp.
target_link_libraries(fingering_gas PUBLIC fingering::core Eigen3::Eigen)
fingering_set_warnings(fingering_gas)

fingering_module_tests(gas)
