# The Python bindings under pytest (python3-pytest), run from <build>/python as a user would import
# them. conftest.py reads the paths below from the environment; the scratch data (a small sample
# dataset, maps, an install) goes to <build>/tests/python/tmp, emptied at each run.
execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import pytest" RESULT_VARIABLE _pytest_rc OUTPUT_QUIET ERROR_QUIET)
if(NOT _pytest_rc EQUAL 0)
  message(STATUS "cbostm: Python binding tests off (no pytest for ${Python3_EXECUTABLE}; python3-pytest)")
  return()
endif()
add_test(NAME python_bindings
         COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider --basetemp=${CMAKE_CURRENT_BINARY_DIR}/tmp
                 ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_bindings PROPERTIES TIMEOUT 900 ENVIRONMENT
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python;CBOSTM_CBOSCAN=$<TARGET_FILE:cboscan>;CBOSTM_SOURCE_DIR=${PROJECT_SOURCE_DIR};CBOSTM_BUILD_DIR=${PROJECT_BINARY_DIR};CBOSTM_EXTERNAL_DATA=${CBOSTM_EXTERNAL_DATA};CBOSTM_CMAKE=${CMAKE_COMMAND}")
