# libFuzzer targets (built only by the fuzz preset; scripts/fuzz.sh runs each one over its seed
# corpus tests/fuzz/corpus/<name>/). Adding a target is one line here, plus fuzz_<name>.cpp and
# its seeds: fingering_fuzz_target(<name> <library the reader lives in>).
# scripts/fuzz.sh builds `fuzz_all`: every target, and none of the libraries' other programs.
add_custom_target(fuzz_all)
function(fingering_fuzz_target name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  add_dependencies(fuzz_all fuzz_${name})
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  fingering_set_warnings(fuzz_${name})
endfunction()

fingering_fuzz_target(dump_custom fingering::particles)
fingering_fuzz_target(dump_local fingering::particles)
fingering_fuzz_target(timestamps_csv fingering::imaging)
fingering_fuzz_target(hdf5_snapshots fingering::particles HDF5::HDF5)  # writes its inputs with HDF5
fingering_fuzz_target(dem_config fingering::simulate)
fingering_fuzz_target(checkpoint fingering::simulate)  # the checksum recomputed inside
fingering_fuzz_target(simulate_config fingering::simulate)  # --print-config's checks
