configure_file(src/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/fingering/core/version.hpp @ONLY)
add_library(fingering_core src/atomic_file.cpp src/checks.cpp src/stderr_capture.cpp src/parse.cpp
  src/progress.cpp src/natural_sort.cpp src/subprocess.cpp src/parallel.cpp src/settings.cpp
  src/folder_lock.cpp)
add_library(fingering::core ALIAS fingering_core)
target_include_directories(fingering_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
target_compile_features(fingering_core PUBLIC cxx_std_20)
# OpenMP is the toolkit's one thread runtime (parallel.hpp); it stays out of core's header, so
# only parallel.cpp is compiled with it.
target_link_libraries(fingering_core PUBLIC Threads::Threads
  PRIVATE OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus)
fingering_set_warnings(fingering_core)
fingering_module_tests(core)
