# One library target per module; see docs/architecture.md for who owns what. Order matters:
# a module comes after the modules it links.
# FINGERING_MODULES (set by the fuzz build) limits the list to the modules a build needs.
if(NOT DEFINED FINGERING_MODULES)
  set(FINGERING_MODULES
    core h5 theory spectral growth imaging particles coarsegrain gas coupling phases dumps results ensemble dem)
endif()
foreach(module ${FINGERING_MODULES})
  add_subdirectory(${module})
endforeach()
