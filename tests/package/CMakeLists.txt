# The installed CMake package, used by a project outside this tree (find_package(koopctl 0.2)).
add_test(NAME package.downstream
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work -P ${CMAKE_CURRENT_SOURCE_DIR}/run_downstream.cmake)
set_tests_properties(package.downstream PROPERTIES TIMEOUT 600)
