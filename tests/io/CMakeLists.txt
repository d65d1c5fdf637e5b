koopctl_add_test(io
  ${CMAKE_CURRENT_SOURCE_DIR}/csv_reader_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/data_table_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/output_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/trajectory_time_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/trajectory_windows_test.cpp)
target_link_libraries(io_test PRIVATE PkgConfig::MATIO)
# Valid .mat files of every layout, written by data_table_test, seed the .mat fuzz target.
target_compile_definitions(io_test PRIVATE KOOPCTL_FUZZ_SEED_DIR="${PROJECT_BINARY_DIR}/fuzz/seeds/mat")
