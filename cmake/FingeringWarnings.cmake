# Warnings for the project's own targets. FINGERING_WERROR (on in the ci presets) makes them errors.
function(fingering_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
  if(FINGERING_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
