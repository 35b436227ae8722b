# One library target per module; see docs/architecture.md for who owns what. Order matters:
# a module comes after the modules it links.
foreach(module core theory spectral growth imaging particles coarsegrain phases results dem)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
