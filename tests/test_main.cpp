// The test executables' main: Eigen's product blocking fixed as in the CLI and the Python module
// (core/resources.hpp), so a test that compares an in-process fit with the CLI's output compares
// the same summation order on any CPU.
#include <gtest/gtest.h>

#include "koopctl/core/resources.hpp"

int main(int argc, char** argv) {
  koopctl::FixEigenBlocking();
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
