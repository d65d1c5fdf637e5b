# The installed CMake package, used by a project outside this tree (find_package(koopctl 0.2)).
set(python_args "")
if(TARGET _koopctl)
  # The installed Python package is imported from the prefix too.
  get_filename_component(python_site ${KOOPCTL_PYTHON_INSTALL_DIR} DIRECTORY)
  set(python_args -DPYTHON=${Python3_EXECUTABLE} -DPYTHON_SITE=${python_site})
endif()
add_test(NAME package.downstream
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} ${python_args}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work -P ${CMAKE_CURRENT_SOURCE_DIR}/run_downstream.cmake)
set_tests_properties(package.downstream PROPERTIES TIMEOUT 600)
