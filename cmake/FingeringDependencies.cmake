# All third-party dependencies, found through CMake config files or pkg-config.
# A missing one stops configure and names the Debian package that provides it
# (scripts/setup.sh installs all of them).

function(fingering_require found name debian_package)
  if(NOT ${found})
    message(FATAL_ERROR
      "fingering: ${name} not found. Install the Debian package '${debian_package}' "
      "(or run scripts/setup.sh, which installs every dependency).")
  endif()
endfunction()

find_package(PkgConfig QUIET)
fingering_require(PkgConfig_FOUND "pkg-config" "pkg-config")

find_package(Eigen3 3.3 QUIET NO_MODULE)
fingering_require(Eigen3_FOUND "Eigen3" "libeigen3-dev")

find_package(GSL QUIET)
fingering_require(GSL_FOUND "GSL" "libgsl-dev")

pkg_check_modules(FFTW3 QUIET IMPORTED_TARGET fftw3)
fingering_require(FFTW3_FOUND "FFTW3 (fftw3.pc)" "libfftw3-dev")

find_package(NLopt QUIET CONFIG)
fingering_require(NLopt_FOUND "NLopt" "libnlopt-cxx-dev")

find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs videoio)
fingering_require(OpenCV_FOUND "OpenCV (core, imgproc, imgcodecs, videoio)" "libopencv-dev")

find_package(ZLIB QUIET)  # crc32 for the PNG check (lib/imaging); gzip dumps (lib/particles)
fingering_require(ZLIB_FOUND "zlib" "zlib1g-dev")

pkg_check_modules(ZSTD QUIET IMPORTED_TARGET libzstd)  # zstd-compressed dumps (lib/particles)
fingering_require(ZSTD_FOUND "zstd (libzstd.pc)" "libzstd-dev")

find_package(JPEG QUIET)  # libjpeg(-turbo) with our error manager (lib/imaging jpeg_decode)
fingering_require(JPEG_FOUND "libjpeg" "libjpeg-dev")

find_package(HDF5 QUIET COMPONENTS C)
fingering_require(HDF5_FOUND "HDF5 (C library)" "libhdf5-dev")

find_package(CLI11 QUIET CONFIG)
fingering_require(CLI11_FOUND "CLI11" "libcli11-dev")

find_package(nlohmann_json 3 QUIET CONFIG)
fingering_require(nlohmann_json_FOUND "nlohmann_json" "nlohmann-json3-dev")

find_package(tomlplusplus 3 QUIET CONFIG)
fingering_require(tomlplusplus_FOUND "toml++" "libtomlplusplus-dev")

find_package(OpenMP QUIET COMPONENTS CXX)
fingering_require(OpenMP_CXX_FOUND "OpenMP (C++)" "g++ (libgomp)")

find_package(Threads REQUIRED)

if(FINGERING_BUILD_TESTS)
  find_package(GTest QUIET CONFIG)
  if(NOT GTest_FOUND)
    find_package(GTest QUIET)
  endif()
  fingering_require(GTest_FOUND "GoogleTest" "libgtest-dev")
endif()

# Python for report scripts and benchmarks: Debian's interpreter, which sees Debian's
# python3-matplotlib/h5py/numpy (a python3 earlier on PATH may be a separate build that does not).
set(FINGERING_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python 3 that sees Debian's matplotlib, h5py, numpy")
