# The one executable. Each subcommand lives in its own cmd_<name>.cpp and registers itself in
# main.cpp through commands.hpp.
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(fingering main.cpp analysis_flags.cpp ${command_sources})
target_link_libraries(fingering PRIVATE fingering::core CLI11::CLI11 nlohmann_json::nlohmann_json)
foreach(module theory spectral growth imaging particles coarsegrain phases results dem)
  if(TARGET fingering::${module})
    target_link_libraries(fingering PRIVATE fingering::${module})
  endif()
endforeach()
target_compile_definitions(fingering PRIVATE
  FINGERING_REPORT_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts/report"
  FINGERING_PYTHON_DEFAULT="${FINGERING_PYTHON}")
fingering_set_warnings(fingering)
