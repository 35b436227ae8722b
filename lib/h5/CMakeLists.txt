# h5: the one RAII layer over the HDF5 C API, private to particles and results (they link it
# PRIVATE). Its header includes hdf5.h, hence HDF5 is PUBLIC here.
add_library(fingering_h5 src/h5.cpp)
add_library(fingering::h5 ALIAS fingering_h5)
target_include_directories(fingering_h5 PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(fingering_h5 PUBLIC fingering::core HDF5::HDF5)
fingering_set_warnings(fingering_h5)
fingering_module_tests(h5)
