# One library target per module; see docs/architecture.md for who owns what. Order matters:
# a module comes after the modules it links.
foreach(module core h5 theory spectral growth imaging particles coarsegrain gas coupling phases dumps results)
  add_subdirectory(${module})
endforeach()
