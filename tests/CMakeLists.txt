# End-to-end tests of the fingering executable (Python 3 standard library only, run under
# Debian's interpreter so that it matches what the report scripts use).
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_*.py)
foreach(test_script ${cli_tests})
  get_filename_component(name ${test_script} NAME_WE)
  add_test(NAME cli.${name}
    COMMAND ${FINGERING_PYTHON} ${test_script}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(cli.${name} PROPERTIES LABELS cli TIMEOUT 900
    ENVIRONMENT "FINGERING_BIN=$<TARGET_FILE:fingering>;FINGERING_SOURCE_DIR=${PROJECT_SOURCE_DIR};FINGERING_PYTHON=${FINGERING_PYTHON}")
endforeach()
