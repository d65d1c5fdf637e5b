// The memory budget: KOOPCTL_MEMORY_LIMIT parsing and the refusal message.

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace koopctl
