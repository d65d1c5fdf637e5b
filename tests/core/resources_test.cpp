// The memory budget: KOOPCTL_MEMORY_LIMIT parsing and the refusal message; Eigen's product
// blocking fixed whatever the CPU.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "koopctl/core/error.hpp"
#include "koopctl/core/resources.hpp"

namespace koopctl {
namespace {

TEST(MemoryBudgetTest, ParsesSizesInPowersOf1024) {
  EXPECT_EQ(ParseMemorySize("1000"), 1000.0);
  EXPECT_EQ(ParseMemorySize("512M"), 512.0 * 1024 * 1024);
  EXPECT_EQ(ParseMemorySize("2.5G"), 2.5 * 1024 * 1024 * 1024);
  EXPECT_EQ(ParseMemorySize("1 T"), 1024.0 * 1024 * 1024 * 1024);
  for (const char* bad : {"", "-1G", "0", "lots", "5X", "1G extra", "nan"}) {
    EXPECT_THROW(ParseMemorySize(bad), InputError) << bad;
  }
}

class EnvironmentLimit : public ::testing::Test {
 protected:
  void TearDown() override { ::unsetenv("KOOPCTL_MEMORY_LIMIT"); }
};

TEST_F(EnvironmentLimit, OverridesTheDefaultAndIsNamedInTheMessage) {
  ::setenv("KOOPCTL_MEMORY_LIMIT", "1M", 1);
  EXPECT_EQ(CurrentMemoryBudget().bytes, 1024.0 * 1024);
  EXPECT_NO_THROW(CheckMemory(1024.0 * 1024, "p.json: collect", "10 rows"));
  try {
    CheckMemory(3.0 * 1024 * 1024, "p.json: collect", "10 rows");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "koopctl: p.json: collect: 10 rows would need about 3 MiB, more than the memory budget of "
                 "1 MiB (KOOPCTL_MEMORY_LIMIT=1M)");
  }
}

TEST_F(EnvironmentLimit, DefaultIsHalfOfPhysicalMemory) {
  ::unsetenv("KOOPCTL_MEMORY_LIMIT");
  const MemoryBudget b = CurrentMemoryBudget();
  // Any machine that builds koopctl has between 256 MiB and 64 TiB.
  EXPECT_GT(b.bytes, 128.0 * 1024 * 1024);
  EXPECT_LT(b.bytes, 32.0 * 1024 * 1024 * 1024 * 1024);
  EXPECT_NE(b.origin.find("half of physical memory"), std::string::npos);
}

TEST_F(EnvironmentLimit, AnEstimateThatCannotBeCountedIsRefused) {
  EXPECT_THROW(CheckMemory(std::numeric_limits<double>::infinity(), "w", "x"), InputError);
  ::setenv("KOOPCTL_MEMORY_LIMIT", "not-a-size", 1);
  EXPECT_THROW(CheckMemory(1, "w", "x"), InputError);
}

// A Gram over 1025 snapshots (one streaming chunk's columns) of 153 regressors, as the fit forms it.
Eigen::MatrixXd ChunkGram() {
  Eigen::MatrixXd theta(153, 1025);
  for (Eigen::Index j = 0; j < theta.cols(); ++j)
    for (Eigen::Index i = 0; i < theta.rows(); ++i) theta(i, j) = std::sin(0.37 * static_cast<double>(i * j + i + 1));
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(153, 153);
  gram.selfadjointView<Eigen::Lower>().rankUpdate(theta);
  return gram.triangularView<Eigen::Lower>();
}

// The cross-machine difference of results/paper (docs/reproducibility.md): a CPU that reports
// another L1/L2 size (here 32 KiB / 256 KiB, as many Intel and AMD cores do) sums the same Gram in
// another order; FixEigenBlocking gives the same bits whatever the CPU reported.
TEST(EigenBlockingTest, TheGramsBitsDoNotDependOnTheCpusCacheSizes) {
  FixEigenBlocking();
  const Eigen::MatrixXd fixed = ChunkGram();
  Eigen::setCpuCacheSizes(32 * 1024, 256 * 1024, 8 * 1024 * 1024);
  const Eigen::MatrixXd other_cpu = ChunkGram();
  EXPECT_GT((other_cpu - fixed).cwiseAbs().maxCoeff(), 0.0) << "Eigen's blocking no longer depends on L1/L2";
  EXPECT_LT((other_cpu - fixed).cwiseAbs().maxCoeff(), 1e-11 * fixed.cwiseAbs().maxCoeff());
  FixEigenBlocking();
  EXPECT_EQ(ChunkGram(), fixed);
}

}  // namespace
}  // namespace koopctl
