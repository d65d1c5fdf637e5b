koopctl_add_test(io
  ${CMAKE_CURRENT_SOURCE_DIR}/data_table_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/output_test.cpp)
target_link_libraries(io_test PRIVATE PkgConfig::MATIO)
