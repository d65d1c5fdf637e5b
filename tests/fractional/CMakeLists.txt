koopctl_add_test(fractional
  ${CMAKE_CURRENT_SOURCE_DIR}/exact_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fast_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/options_test.cpp)
