# The dump front end's analysis: snapshots -> phases, interface, coarse-grained fields, P at the
# interface, the shared growth analysis, Y(t).
add_library(fingering_dumps src/dumps.cpp)
add_library(fingering::dumps ALIAS fingering_dumps)
target_include_directories(fingering_dumps PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(fingering_dumps PUBLIC cxx_std_20)
target_link_libraries(fingering_dumps
  PUBLIC fingering::core fingering::particles fingering::phases fingering::coarsegrain
         fingering::growth fingering::theory fingering::imaging opencv_core)
fingering_set_warnings(fingering_dumps)
fingering_module_tests(dumps)
