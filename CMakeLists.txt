cmake_minimum_required(VERSION 3.25)
project(koopctl VERSION 0.2.0 DESCRIPTION "Data-driven control workbench for robot manipulators" LANGUAGES CXX)

option(KOOPCTL_BUILD_TESTS "Build the GoogleTest suites" ON)
option(KOOPCTL_BUILD_BENCHMARKS "Build the Google Benchmark programs in tests/bench" ON)
option(KOOPCTL_BUILD_PYTHON "Build the Python module when pybind11 and Python 3 are found" ON)

option(KOOPCTL_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer (any report aborts)" OFF)
option(KOOPCTL_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)

# Sanitizers and fuzzing instrument every target, the library included, so they are set before
# any target is defined. scripts/test.sh builds one such folder with clang: the whole test suite
# and the fuzz targets share it.
if(KOOPCTL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    # What it leaves out, and why, is in the file.
    add_compile_options(-fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/cmake/sanitize_ignorelist.txt)
  endif()
endif()
if(KOOPCTL_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "KOOPCTL_BUILD_FUZZERS needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage only where input is read (what the allowlist says, and why).
  add_compile_options(-fsanitize=fuzzer-no-link
                      -fsanitize-coverage-allowlist=${CMAKE_CURRENT_SOURCE_DIR}/cmake/fuzz_coverage_allowlist.txt)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(NLopt 2.7 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(TBB 2021 REQUIRED)
# libmatio (MATLAB .mat files) ships a pkg-config file, no CMake package.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
# URDF arms: urdfdom parses the file, orocos KDL computes the dynamics (model/urdf_plant.hpp). Both
# ship pkg-config files. Debian's kdl_parser is not used: it pulls in ROS.
pkg_check_modules(KDL REQUIRED IMPORTED_TARGET orocos-kdl>=1.5)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom>=3.0)
# zlib: compressed .mat variables are inflated (within the memory budget) to be checked before
# matio reads them.
find_package(ZLIB REQUIRED)
# ALGLIB (libalglib-dev): the QP solver of koopman_mpc (minqp). Its CMake config sets variables,
# no imported target, so the library is linked by path.
find_package(ALGLIB REQUIRED)
# MPI (optional): distributed sweeps under mpirun or srun (core/dist.hpp). On when an MPI with C++
# support is found; -DKOOPCTL_MPI=OFF builds the one-process fallback (the sanitizer build does:
# OpenMPI is not leak-clean under LeakSanitizer). Either way there is one library.
if(NOT DEFINED KOOPCTL_MPI OR KOOPCTL_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
option(KOOPCTL_MPI "Build with MPI (distributed sweep; off: one process)" ${MPI_CXX_FOUND})
if(KOOPCTL_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "KOOPCTL_MPI is ON but no MPI was found (libopenmpi-dev)")
endif()

# Warnings live on an interface target so that every koopctl target gets the same set.
add_library(koopctl_warnings INTERFACE)
target_compile_options(koopctl_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

# The one library. Each module lists its own sources in src/<module>/sources.cmake.
add_library(koopctl)
add_library(koopctl::koopctl ALIAS koopctl)
target_compile_features(koopctl PUBLIC cxx_std_20)
include(GNUInstallDirs)
configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/koopctl/version.hpp @ONLY)
target_include_directories(koopctl PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The warnings target is a build-time policy, not part of the installed interface.
target_link_libraries(koopctl
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE Ceres::ceres NLopt::nlopt TBB::tbb PkgConfig::MATIO PkgConfig::KDL PkgConfig::URDFDOM ZLIB::ZLIB ${ALGLIB_LIB}
          $<BUILD_INTERFACE:koopctl_warnings>)
target_include_directories(koopctl SYSTEM PRIVATE ${ALGLIB_INCLUDE_DIRS})
if(KOOPCTL_MPI)
  # Linked only: MPI's headers are seen by src/core/dist_mpi.cpp alone (src/core/sources.cmake).
  target_link_libraries(koopctl PRIVATE $<LINK_ONLY:MPI::MPI_CXX>)
endif()
set(KOOPCTL_MODULES core model fractional koopman control sim report io tune app)
foreach(module IN LISTS KOOPCTL_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${module}/sources.cmake)
    include(src/${module}/sources.cmake)
  endif()
endforeach()

# Unity builds (-DCMAKE_UNITY_BUILD=ON, the sanitizer folder of scripts/test.sh) compile a few
# files alone: they define names that another file of their target defines too, or use a type
# that an earlier file of the batch only declares.
set_source_files_properties(src/koopman/dictionaries/concatenation.cpp src/koopman/dictionaries/input_product.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# The Python extension links the static library into a shared object.
set_target_properties(koopctl PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_executable(koopctl_cli src/cli/main.cpp)
set_target_properties(koopctl_cli PROPERTIES OUTPUT_NAME koopctl)
target_link_libraries(koopctl_cli PRIVATE koopctl::koopctl CLI11::CLI11 koopctl_warnings)

include(cmake/install.cmake)

# Debian's interpreter by default, for the module and the Python tests: python3-numpy, -pandas
# and -pytest are installed for it (a pyenv or virtualenv python3 earlier on PATH may lack them).
# -DPython3_EXECUTABLE overrides.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
if(KOOPCTL_BUILD_PYTHON)
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG)
  if(Python3_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "koopctl: no pybind11 or Python 3 development files; the Python module is not built")
  endif()
endif()

if(KOOPCTL_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(KOOPCTL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
