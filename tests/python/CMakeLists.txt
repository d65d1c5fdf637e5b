# The Python module's tests (pytest), against the CLI built beside it.
add_test(NAME python.pytest
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python.pytest PROPERTIES TIMEOUT 600
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;KOOPCTL_BINARY=$<TARGET_FILE:koopctl_cli>;KOOPCTL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
