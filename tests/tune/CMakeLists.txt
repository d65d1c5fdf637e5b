koopctl_add_test(tune
  ${CMAKE_CURRENT_SOURCE_DIR}/cost_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/robust_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/tuner_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/evaluator_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/tune_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/tune_cli_test.cpp)
add_dependencies(tune_test koopctl_cli)
