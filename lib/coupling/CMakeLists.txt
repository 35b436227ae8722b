# coupling: between the DEM and the gas (docs/gas.md): the Koch-Hill drag as CFDEMcoupling
# implements it, minimum fluidisation, the void fraction of particles on the gas grid (deposited
# with the coarse-graining kernels of lib/coarsegrain), per-particle fluid forces (Eq. 6) and the
# momentum-exchange fields for the gas (Eq. 5).
add_library(fingering_coupling src/drag.cpp src/deposition.cpp src/exchange.cpp)
add_library(fingering::coupling ALIAS fingering_coupling)
target_include_directories(fingering_coupling
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> PRIVATE src)
target_compile_features(fingering_coupling PUBLIC cxx_std_20)
target_link_libraries(fingering_coupling PUBLIC fingering::gas fingering::coarsegrain fingering::core Eigen3::Eigen)
fingering_set_warnings(fingering_coupling)

fingering_module_tests(coupling)
