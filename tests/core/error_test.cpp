#include "koopctl/core/error.hpp"

#include <gtest/gtest.h>

namespace koopctl {
namespace {

TEST(ErrorTest, ThrowUnlessCarriesTheStreamedMessage) {
  const double m = -1.0;
  try {
    KOOPCTL_THROW_UNLESS(m > 0, "plant.m1: expected a positive mass, got " << m);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "koopctl: plant.m1: expected a positive mass, got -1");
  }
}

TEST(ErrorTest, DemandNamesTheCondition) {
  try {
    KOOPCTL_DEMAND(1 + 1 == 3);
    FAIL() << "expected LogicError";
  } catch (const LogicError& e) {
    EXPECT_NE(std::string(e.what()).find("1 + 1 == 3"), std::string::npos);
  }
}

}  // namespace
}  // namespace koopctl
