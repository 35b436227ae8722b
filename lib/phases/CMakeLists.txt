# Particles -> phases: heavy/light classification, slab rendering, particle-based interface.
add_library(fingering_phases src/phases.cpp)
add_library(fingering::phases ALIAS fingering_phases)
target_include_directories(fingering_phases PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(fingering_phases PUBLIC fingering::core fingering::particles opencv_core Eigen3::Eigen)
fingering_set_warnings(fingering_phases)
fingering_module_tests(phases fingering::imaging opencv_imgcodecs)
