# One library target per module; see docs/architecture.md for who owns what. Order matters:
# a module comes after the modules it links.
foreach(module core h5 theory spectral growth imaging particles coarsegrain phases results)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
