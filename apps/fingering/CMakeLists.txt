# The one executable. Each subcommand lives in its own cmd_<name>.cpp and registers itself in
# main.cpp through commands.hpp.
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(fingering main.cpp analysis_flags.cpp basis_warning.cpp particle_flags.cpp theory_flags.cpp theory_print.cpp dumps_print.cpp ${command_sources})
target_link_libraries(fingering PRIVATE
  fingering::core fingering::theory fingering::spectral fingering::growth fingering::imaging
  fingering::particles fingering::coarsegrain fingering::phases fingering::dumps fingering::results
  fingering::ensemble
  fingering::dem CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(fingering PRIVATE
  FINGERING_REPORT_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts/report"
  FINGERING_PYTHON_DEFAULT="${FINGERING_PYTHON}")
fingering_set_warnings(fingering)
