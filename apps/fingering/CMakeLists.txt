# The one executable. Each subcommand lives in its own cmd_<name>.cpp and registers itself in
# main.cpp through commands.hpp.
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(fingering main.cpp help_format.cpp analysis_flags.cpp basis_warning.cpp particle_flags.cpp theory_flags.cpp theory_print.cpp dumps_print.cpp ${command_sources})
target_link_libraries(fingering PRIVATE
  fingering::core fingering::theory fingering::spectral fingering::growth fingering::imaging
  fingering::particles fingering::coarsegrain fingering::phases fingering::dumps fingering::results
  fingering::ensemble
  fingering::simulate CLI11::CLI11 nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
target_compile_definitions(fingering PRIVATE
  FINGERING_REPORT_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts/report"
  FINGERING_PYTHON_DEFAULT="${FINGERING_PYTHON}")
fingering_set_warnings(fingering)
# The source commit, refreshed at every build (cmake/source_commit.cmake; the file is rewritten
# only when the commit changes).
set(FINGERING_SOURCE_COMMIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/source_commit.cpp)
add_custom_target(fingering_source_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${FINGERING_SOURCE_COMMIT_CPP}
    -P ${PROJECT_SOURCE_DIR}/cmake/source_commit.cmake
  BYPRODUCTS ${FINGERING_SOURCE_COMMIT_CPP} VERBATIM)
target_sources(fingering PRIVATE ${FINGERING_SOURCE_COMMIT_CPP})
target_include_directories(fingering PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(fingering fingering_source_commit)

# ---- cmake --install (README "Install") ------------------------------------------------------
# <prefix>/bin/fingering finds its report scripts at ../share/fingering/report (cmd_report.cpp,
# scripts_dir()); the report's own package (scripts/report/fingering_report) goes with them.
install(TARGETS fingering RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scripts/report/
  DESTINATION ${CMAKE_INSTALL_DATADIR}/fingering/report
  FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
# Bash completion: the script asks `fingering ... --help` for subcommands and flags at completion
# time, so it stays true as commands change.
install(FILES ${PROJECT_SOURCE_DIR}/scripts/completion/fingering.bash
  DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME fingering)
# The man page, from --help and --version (Debian's help2man); skipped, with a note, without it.
find_program(FINGERING_HELP2MAN help2man)
if(FINGERING_HELP2MAN)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fingering.1
    COMMAND ${FINGERING_HELP2MAN} --no-info --no-discard-stderr
      --name "Rayleigh-Taylor-like fingering in binary granular beds"
      --output ${CMAKE_CURRENT_BINARY_DIR}/fingering.1 $<TARGET_FILE:fingering>
    DEPENDS fingering VERBATIM)
  add_custom_target(fingering_man ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/fingering.1)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/fingering.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "fingering: help2man not found (Debian package help2man): no man page is installed")
endif()
