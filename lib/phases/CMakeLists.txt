# Particles -> phases: heavy/light classification, slab rendering, particle-based interface,
# the rendered frames of a run (frames.cpp: imaging writes the frame files).
add_library(fingering_phases src/phases.cpp src/frames.cpp)
add_library(fingering::phases ALIAS fingering_phases)
target_include_directories(fingering_phases PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(fingering_phases PUBLIC fingering::core fingering::particles opencv_core Eigen3::Eigen
  PRIVATE fingering::imaging nlohmann_json::nlohmann_json)
fingering_set_warnings(fingering_phases)
fingering_module_tests(phases fingering::imaging fingering::dumps fingering::growth opencv_imgcodecs)
