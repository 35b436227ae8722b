# results.h5 and summary.json: the one owner of their layout (docs/formats.md).
add_library(fingering_results src/h5.cpp src/analysis_io.cpp src/outputs.cpp src/images_io.cpp
  src/dumps_io.cpp)
add_library(fingering::results ALIAS fingering_results)
target_include_directories(fingering_results PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(fingering_results
  PUBLIC fingering::core fingering::growth fingering::imaging fingering::dumps nlohmann_json::nlohmann_json
  PRIVATE HDF5::HDF5 fingering::theory)
fingering_set_warnings(fingering_results)
fingering_module_tests(results HDF5::HDF5)
