# Tests of the Python package (python/), the notebooks (examples/) and `cmake --install`, each
# run under Debian's interpreter (FINGERING_PYTHON) with the standard library's unittest.
set(python_env
  "FINGERING_BIN=$<TARGET_FILE:fingering>"
  "FINGERING_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "FINGERING_PYTHON=${FINGERING_PYTHON}"
  "FINGERING_BUILD_DIR=${PROJECT_BINARY_DIR}")
if(TARGET fingering_python)
  list(APPEND python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python")
  foreach(name test_theory test_analyse_interface test_front_ends test_simulate test_notebooks)
    add_test(NAME python.${name}
      COMMAND ${FINGERING_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.py
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python.${name} PROPERTIES LABELS python TIMEOUT 600
      ENVIRONMENT "${python_env}")
  endforeach()
endif()
add_test(NAME install.test_sweep_bin
  COMMAND ${FINGERING_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_bin.py
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(install.test_sweep_bin PROPERTIES LABELS install TIMEOUT 120
  ENVIRONMENT "FINGERING_SOURCE_DIR=${PROJECT_SOURCE_DIR};FINGERING_PYTHON=${FINGERING_PYTHON}")
# Without PYTHONPATH or FINGERING_BIN: the installed tree must stand on its own.
add_test(NAME install.test_install
  COMMAND ${CMAKE_COMMAND} -E env --unset=FINGERING_BIN --unset=PYTHONPATH
    ${FINGERING_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_install.py
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(install.test_install PROPERTIES LABELS install TIMEOUT 900
  ENVIRONMENT "FINGERING_SOURCE_DIR=${PROJECT_SOURCE_DIR};FINGERING_PYTHON=${FINGERING_PYTHON};FINGERING_BUILD_DIR=${PROJECT_BINARY_DIR};FINGERING_PYTHON_MODULE=$<BOOL:${FINGERING_PYTHON_MODULE}>")
