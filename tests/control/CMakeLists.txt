koopctl_add_test(control ${CMAKE_CURRENT_SOURCE_DIR}/fosmc_fast_test.cpp)
