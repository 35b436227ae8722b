# One library target per module; see docs/architecture.md for who owns what. Order matters:
# a module comes after the modules it links.
# FINGERING_MODULES (set by the fuzz build) limits the list to the modules a build needs.
if(NOT DEFINED FINGERING_MODULES)
  set(FINGERING_MODULES core theory spectral growth imaging particles coarsegrain phases results)
endif()
foreach(module ${FINGERING_MODULES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
