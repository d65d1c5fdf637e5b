# pytest over tests/python: koopctl's files and solves checked with numpy and pandas
# (test_identify.py), and the Python module against the CLI (test_koopctl.py, needs _koopctl).
add_test(NAME python.pytest
  COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python.pytest PROPERTIES TIMEOUT 900 COST 1000
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;KOOPCTL_BINARY=$<TARGET_FILE:koopctl_cli>;KOOPCTL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
