# fingering::theory — the paper's dispersion relations (Eqs. 8–12), the exact viscous two-layer
# Rayleigh–Taylor relation (Chandrasekhar 1961, §94), viscosity inversion, the viscosity correlation
# of ref. [26], μ(I) rheology and the yield parameter (Eqs. 13–18). See docs/theory.md.
add_library(fingering_theory
  src/bed.cpp
  src/dispersion.cpp
  src/fastest_mode.cpp
  src/viscosity.cpp
  src/rheology.cpp
  src/solvers.cpp
  src/summaries.cpp)
add_library(fingering::theory ALIAS fingering_theory)
target_include_directories(fingering_theory
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE src)
target_compile_features(fingering_theory PUBLIC cxx_std_20)
# GSL stays private: no GSL type appears in the public headers.
target_link_libraries(fingering_theory PUBLIC fingering::core PRIVATE GSL::gsl)
fingering_set_warnings(fingering_theory)
# The tests build the 4×4 interface determinant with Eigen as an independent check.
fingering_module_tests(theory Eigen3::Eigen)
