add_library(fingering_results src/h5.cpp src/analysis_io.cpp)
add_library(fingering::results ALIAS fingering_results)
target_include_directories(fingering_results PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(fingering_results
  PUBLIC fingering::core fingering::growth nlohmann_json::nlohmann_json
  PRIVATE HDF5::HDF5 fingering::theory)
fingering_set_warnings(fingering_results)
fingering_module_tests(results HDF5::HDF5)
