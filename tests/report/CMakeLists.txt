koopctl_add_test(report ${CMAKE_CURRENT_SOURCE_DIR}/metrics_test.cpp)
