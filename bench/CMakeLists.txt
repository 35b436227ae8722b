# Benchmark programs (see bench/README.md). Built with the project so they stay compilable;
# never registered with ctest: timings are run by hand through bench/*/run.sh.
#
# Defined elsewhere, next to the code it measures:
#   fingering_particles_bench_parse_dump  lib/particles/CMakeLists.txt (lib/particles/bench/)

# The floor of `fingering images`: decoding the frames and nothing else.
add_executable(fingering_bench_decode_only images/decode_only.cpp)
target_link_libraries(fingering_bench_decode_only PRIVATE opencv_core opencv_imgcodecs Threads::Threads)
fingering_set_warnings(fingering_bench_decode_only)

# Coarse-graining against bench/coarsegrain_numpy.py.
add_executable(fingering_coarsegrain_bench coarsegrain_bench.cpp)
target_link_libraries(fingering_coarsegrain_bench PRIVATE fingering::coarsegrain)
fingering_set_warnings(fingering_coarsegrain_bench)

# CPU time per frame of each extraction stage (decode, Otsu, segment, the interface rules).
add_executable(fingering_bench_extract_stages images/extract_stages.cpp)
target_link_libraries(fingering_bench_extract_stages PRIVATE fingering::imaging)
fingering_set_warnings(fingering_bench_extract_stages)

# Wall and CPU time per pass of the dump custom reader, fresh arrays per snapshot or reused.
add_executable(fingering_bench_parse_cpu dumps/parse_cpu.cpp)
target_link_libraries(fingering_bench_parse_cpu PRIVATE fingering::particles)
fingering_set_warnings(fingering_bench_parse_cpu)

# One coupling step of the gas at the paper's scale (docs/gas.md, "Speed").
add_executable(fingering_bench_gas_exchange gas/exchange_bench.cpp)
target_link_libraries(fingering_bench_gas_exchange PRIVATE fingering::coupling)
fingering_set_warnings(fingering_bench_gas_exchange)

# The DEM stepping loop alone (bench/dem/step_bench.cpp; profiles under callgrind).
add_executable(fingering_dem_step_bench dem/step_bench.cpp)
target_link_libraries(fingering_dem_step_bench PRIVATE fingering::dem)
fingering_set_warnings(fingering_dem_step_bench)

# Calibration of the onset and of k_c over synthetic interfaces (docs/calibration.md, "The onset
# and k_c"); the cases are shared with lib/growth/tests/onset_calibration_test.cpp.
add_executable(fingering_bench_onset_kc calibration/onset_kc.cpp)
target_include_directories(fingering_bench_onset_kc PRIVATE ${PROJECT_SOURCE_DIR}/lib/growth/tests)
target_link_libraries(fingering_bench_onset_kc PRIVATE fingering::growth)
fingering_set_warnings(fingering_bench_onset_kc)
