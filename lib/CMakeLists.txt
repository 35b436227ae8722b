# One library target per module; see docs/architecture.md for who owns what. A module comes after
# the modules it links: the analysis chain (core .. dumps), the gas and its coupling, results (the
# analyses' files, and the fluidisation curve's, a coupling value type), ensemble (replicates
# combined, reading results files), then the generator: the
# engine (dem) and the run around it (simulate).
# FINGERING_MODULES (set by the fuzz build) limits the list to the modules a build needs.
if(NOT DEFINED FINGERING_MODULES)
  set(FINGERING_MODULES
    core h5 theory spectral growth imaging particles coarsegrain phases dumps gas coupling results
    ensemble dem simulate)
endif()
foreach(module ${FINGERING_MODULES})
  add_subdirectory(${module})
endforeach()
