# The rangebrep Python module (issue 7), built with pybind11 against
# Debian's /usr/bin/python3 (the machine's default python3 may be another
# interpreter, whose modules could not load this one). setup.py builds this
# target for pip.
# RANGEBREP_PYTHON_EXECUTABLE: src/CMakeLists.txt.
set(Python_EXECUTABLE ${RANGEBREP_PYTHON_EXECUTABLE})
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "rangebrep: no pybind11, so no Python module")
  return()
endif()
message(STATUS "rangebrep: Python module for ${Python_EXECUTABLE}")
pybind11_add_module(rangebrep_python MODULE rangebrep_module.cc)
set_target_properties(rangebrep_python PROPERTIES
  OUTPUT_NAME rangebrep
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(rangebrep_python PRIVATE rangebrep)
target_compile_definitions(rangebrep_python PRIVATE
  RANGEBREP_VERSION="${PROJECT_VERSION}")

if(RANGEBREP_BUILD_TESTS)
  # pytest (Debian python3-pytest) on the module as built here; the
  # tests find the checkout's data and the command line from these.
  add_test(NAME python COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;RANGEBREP_SOURCE_DIR=${PROJECT_SOURCE_DIR};RANGEBREP_CLI=$<TARGET_FILE:rangebrep_cli>;RANGEBREP_BUILD_DIR=${PROJECT_BINARY_DIR}")
endif()
