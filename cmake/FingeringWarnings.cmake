# Warnings for the project's own targets. FINGERING_WERROR (on in the ci presets) makes them errors.
function(fingering_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # g++ 12 at -O3 reports std::string concatenation as overlapping memcpy (GCC bug 105329);
    # clang (the fuzz build) has no such warning and would reject the option.
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(FINGERING_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
