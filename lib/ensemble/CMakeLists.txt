# ensemble: replicate runs of one system combined (mean n(k_c) with the spread's s.e., the k_c
# distribution, lambda_c, chi^2 of the spread against the fit errors) and the ensemble JSON.
# Reads results files through the private HDF5 layer, like results.
add_library(fingering_ensemble src/ensemble.cpp src/ensemble_io.cpp)
add_library(fingering::ensemble ALIAS fingering_ensemble)
target_include_directories(fingering_ensemble PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(fingering_ensemble
  PUBLIC fingering::core nlohmann_json::nlohmann_json
  PRIVATE fingering::h5 GSL::gsl)
fingering_set_warnings(fingering_ensemble)
fingering_module_tests(ensemble HDF5::HDF5)
