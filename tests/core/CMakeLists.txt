koopctl_add_test(core
  ${CMAKE_CURRENT_SOURCE_DIR}/config_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/error_test.cpp)
