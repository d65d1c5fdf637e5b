koopctl_add_test(app LONG "ReproduceTest.*:KillTest.*"
  ${CMAKE_CURRENT_SOURCE_DIR}/claims_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/control_fit_cli_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/hardening_cli_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/kill_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/koopman_cli_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/malformed_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/nothing_lost_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/readme_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/robust_cli_test.cpp

  ${CMAKE_CURRENT_SOURCE_DIR}/identify_workflow_test.cpp)
add_dependencies(app_test koopctl_cli)
if(KOOPCTL_SANITIZE)
  target_compile_definitions(app_test PRIVATE KOOPCTL_SANITIZED=1)
endif()
