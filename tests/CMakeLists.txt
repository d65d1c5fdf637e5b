find_package(GTest REQUIRED)
include(GoogleTest)

# koopctl_add_test(<module> <sources...>): one test executable per module, mirroring src/.
function(koopctl_add_test module)
  add_executable(${module}_test ${ARGN})
  target_link_libraries(${module}_test PRIVATE koopctl::koopctl GTest::gtest_main koopctl_warnings)
  target_compile_definitions(${module}_test PRIVATE
    KOOPCTL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" KOOPCTL_BINARY="$<TARGET_FILE:koopctl_cli>")
  gtest_discover_tests(${module}_test TEST_PREFIX "${module}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

foreach(module IN LISTS KOOPCTL_MODULES ITEMS cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

# Compiled alone in unity builds (see the top-level CMakeLists.txt): file-local names that another
# test file of the same executable defines too.
foreach(file IN ITEMS control/gains_test.cpp io/output_test.cpp tune/evaluator_test.cpp tune/tune_test.cpp
                      app/robust_cli_test.cpp app/plot_test.cpp app/reproduce_test.cpp)
  get_filename_component(dir ${file} DIRECTORY)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/${file}
    DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endforeach()

# Off in builds whose flags a plain downstream project cannot link against (sanitizers).
option(KOOPCTL_TEST_PACKAGE "Test the installed CMake package with a downstream project" ON)
if(KOOPCTL_TEST_PACKAGE)
  add_subdirectory(package)
endif()

if(KOOPCTL_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Checks against independent Python tools (Debian's python3-pytest, -numpy, -pandas, installed by
# scripts/install_deps.sh) and of the Python module: a missing tool fails rather than skips.
if(NOT Python3_Interpreter_FOUND)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
endif()
add_subdirectory(python)
