# results.h5 and summary.json: the one owner of their layout (docs/formats.md).
add_library(fingering_results src/h5.cpp src/analysis_io.cpp src/outputs.cpp src/images_io.cpp
  src/dumps_io.cpp src/fluidisation_io.cpp)
add_library(fingering::results ALIAS fingering_results)
target_include_directories(fingering_results PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# HDF5 only through the private layer fingering::h5 (hdf5.h never reaches users of results).
# coupling for the fluidisation curve's value type (coupling/fluidisation_curve.hpp).
target_link_libraries(fingering_results
  PUBLIC fingering::core fingering::growth fingering::imaging fingering::dumps
    fingering::coupling nlohmann_json::nlohmann_json
  PRIVATE fingering::h5 fingering::theory)
fingering_set_warnings(fingering_results)
# The tests read files back with the HDF5 C API directly, and h5py (results_h5py_check.py).
fingering_module_tests(results HDF5::HDF5)
if(TARGET fingering_results_tests)
  target_compile_definitions(fingering_results_tests PRIVATE
    FINGERING_PYTHON="${FINGERING_PYTHON}"
    FINGERING_RESULTS_H5PY_CHECK="${CMAKE_CURRENT_SOURCE_DIR}/tests/results_h5py_check.py")
endif()
