# Warnings for the project's own targets. FINGERING_WERROR (on in the ci presets) makes them errors.
function(fingering_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough
    # g++ 12 at -O3 reports std::string concatenation as overlapping memcpy (GCC bug 105329).
    -Wno-restrict)
  if(FINGERING_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
