koopctl_add_test(control
  ${CMAKE_CURRENT_SOURCE_DIR}/pid_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fosmc_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fosmc_fast_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/excitation_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/factory_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gains_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/koopman_mpc_test.cpp)
