koopctl_add_test(io ${CMAKE_CURRENT_SOURCE_DIR}/output_test.cpp)
