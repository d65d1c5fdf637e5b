koopctl_add_test(model
  ${CMAKE_CURRENT_SOURCE_DIR}/two_link_arm_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plant_config_test.cpp)
