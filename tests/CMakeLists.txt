find_package(GTest REQUIRED)
include(GoogleTest)

# Whole pipelines (a reproduction; a test that kills a writer nine times) run several times slower
# under the sanitizers: about 430 s of CPU for ReproduceTest.PaperStudy... there.
set(KOOPCTL_LONG_TEST_TIMEOUT 600)
if(KOOPCTL_SANITIZE)
  set(KOOPCTL_LONG_TEST_TIMEOUT 1800)
endif()

# koopctl_add_test(<module> [LONG <gtest filter>] <sources...>): one test executable per module,
# mirroring src/. The LONG tests start first under `ctest -j` (COST), so that the short ones fill
# the other cores around them, and have KOOPCTL_LONG_TEST_TIMEOUT.
function(koopctl_add_test module)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "LONG" "")
  add_executable(${module}_test ${arg_UNPARSED_ARGUMENTS} ${PROJECT_SOURCE_DIR}/tests/test_main.cpp)
  target_link_libraries(${module}_test PRIVATE koopctl::koopctl GTest::gtest koopctl_warnings)
  target_compile_definitions(${module}_test PRIVATE
    KOOPCTL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" KOOPCTL_BINARY="$<TARGET_FILE:koopctl_cli>")
  if(arg_LONG)
    gtest_discover_tests(${module}_test TEST_PREFIX "${module}." TEST_FILTER "${arg_LONG}" DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT ${KOOPCTL_LONG_TEST_TIMEOUT} COST 1000)
    gtest_discover_tests(${module}_test TEST_PREFIX "${module}." TEST_FILTER "-${arg_LONG}" DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT 600)
  else()
    gtest_discover_tests(${module}_test TEST_PREFIX "${module}." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endfunction()

foreach(module IN LISTS KOOPCTL_MODULES ITEMS cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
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
