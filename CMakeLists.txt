cmake_minimum_required(VERSION 3.25)
project(fingering VERSION 0.1.0 LANGUAGES C CXX)  # C: FindHDF5 probes with a C compile

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

option(FINGERING_WERROR "Treat compiler warnings as errors" OFF)
option(FINGERING_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FINGERING_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
# The fuzz preset: clang, libFuzzer + ASan + UBSan, only the fuzz targets of tests/fuzz and the
# libraries they read with (scripts/fuzz.sh builds and runs it).
option(FINGERING_FUZZ "Build only the libFuzzer targets (clang)" OFF)
include(GNUInstallDirs)          # cmake --install: bin/, share/fingering/, share/man/ (README "Install")

include(FingeringDependencies)   # every find_package, with the Debian package to install
include(FingeringWarnings)       # fingering_set_warnings(target)

if(FINGERING_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "fingering: FINGERING_FUZZ needs clang++ (libFuzzer); use the fuzz preset")
  endif()
  # Libraries get coverage instrumentation without libFuzzer's main; the targets link it.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  set(FINGERING_BUILD_TESTS OFF)
  # The config's target links simulate: the engine (dem), the gas and its coupling (coupling:
  # coarsegrain), as in the full build.
  set(FINGERING_MODULES core h5 particles imaging coarsegrain gas coupling dem simulate)
endif()

if(FINGERING_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(FINGERING_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

# Helper: one unit-test executable per module, registered with ctest.
function(fingering_module_tests module)
  if(NOT FINGERING_BUILD_TESTS)
    return()
  endif()
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  if(NOT test_sources)
    return()
  endif()
  add_executable(fingering_${module}_tests ${test_sources})
  target_link_libraries(fingering_${module}_tests PRIVATE fingering::${module} GTest::gtest_main ${ARGN})
  # EXPECT_INPUT_ERROR and other helpers shared by every module's tests.
  target_include_directories(fingering_${module}_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(fingering_${module}_tests PRIVATE
    FINGERING_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FINGERING_SAMPLES_DIR="${PROJECT_SOURCE_DIR}/data_samples")
  fingering_set_warnings(fingering_${module}_tests)
  gtest_discover_tests(fingering_${module}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module})
endfunction()

add_subdirectory(lib)
if(FINGERING_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(apps/fingering)
# The Python package (python/, docs/python.md): on by default when Debian's pybind11 is there; not
# under the sanitizers (an ASan extension cannot be loaded into a plain python3).
# Built for FINGERING_PYTHON (FindPython mode, so no other python3 on PATH is consulted).
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE ${FINGERING_PYTHON})
find_package(pybind11 CONFIG QUIET)
if(pybind11_FOUND AND NOT FINGERING_SANITIZE)
  set(python_module_default ON)
else()
  set(python_module_default OFF)
endif()
option(FINGERING_PYTHON_MODULE "Build the Python package fingering (pybind11)" ${python_module_default})
if(FINGERING_PYTHON_MODULE)
  fingering_require(pybind11_FOUND "pybind11" "pybind11-dev python3-pybind11")
  add_subdirectory(python)
endif()
add_subdirectory(bench)  # benchmark programs: built, never run by ctest (bench/README.md)
if(FINGERING_BUILD_TESTS)
  add_subdirectory(tests)
  add_subdirectory(tests/python)  # the Python package, the notebooks, an install (tests/python)
endif()
