# simulate: the run of `fingering simulate` around the engine of lib/dem (docs/generator.md,
# docs/architecture.md "The generator"): the config, what it makes of the engine, the initial
# state, the one time loop (Driver) and its hooks — the gas coupling (lib/gas + lib/coupling),
# snapshots, log, checkpoints —, resume, sweeps, the fluidisation curve and the LIGGGHTS export.
add_library(fingering_simulate
  src/config.cpp
  src/presets.cpp
  src/setup.cpp
  src/driver.cpp
  src/checkpoint.cpp
  src/run_hooks.cpp
  src/initial.cpp
  src/gas_coupling.cpp
  src/run.cpp
  src/sweep.cpp
  src/fluidisation.cpp
  src/liggghts_export.cpp)
add_library(fingering::simulate ALIAS fingering_simulate)
target_include_directories(fingering_simulate
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> PRIVATE src)
target_compile_features(fingering_simulate PUBLIC cxx_std_20)
target_link_libraries(fingering_simulate
  PUBLIC fingering::dem fingering::particles fingering::coupling fingering::gas fingering::core
  PRIVATE tomlplusplus::tomlplusplus)
fingering_set_warnings(fingering_simulate)

fingering_module_tests(simulate)
