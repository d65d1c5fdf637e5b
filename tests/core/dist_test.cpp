// core/dist.hpp in one process (no launcher: rank 0 of 1, whether or not built with MPI): the
// dealer hands out every item once, in increasing chunks, and Stop ends the dealing; CheckFirst
// rethrows the local failure unchanged; the gathers return the local values.

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "koopctl/core/dist.hpp"

namespace koopctl {
namespace {

TEST(DistTest, DealerHandsOutEveryItemOnceInIncreasingChunks) {
  ASSERT_EQ(dist::Size(), 1);
  for (const size_t chunk : {size_t{1}, size_t{3}, size_t{10}}) {
    dist::Dealer dealer(7, chunk);
    std::vector<size_t> seen;
    while (const auto share = dealer.Next()) {
      EXPECT_LT(share->first, share->second);
      EXPECT_LE(share->second - share->first, chunk);
      for (size_t i = share->first; i < share->second; ++i) seen.push_back(i);
    }
    EXPECT_EQ(seen, (std::vector<size_t>{0, 1, 2, 3, 4, 5, 6})) << "chunk " << chunk;
    EXPECT_FALSE(dealer.Next().has_value());  // stays dealt out
  }
  dist::Dealer none(0, 4);
  EXPECT_FALSE(none.Next().has_value());
}

TEST(DistTest, StopEndsTheDealing) {
  dist::Dealer dealer(100, 2);
  ASSERT_TRUE(dealer.Next().has_value());
  dealer.Stop();
  EXPECT_FALSE(dealer.Next().has_value());
}

TEST(DistTest, OneProcessChecksRethrowTheLocalFailureAndGathersAreTheLocalValues) {
  EXPECT_NO_THROW(dist::CheckFirst(nullptr, 5));
  const auto failure = std::make_exception_ptr(std::runtime_error("scenario 3"));
  EXPECT_THROW(
      {
        try {
          dist::CheckFirst(failure, 3);
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "scenario 3");
          throw;
        }
      },
      std::runtime_error);
  const std::vector<double> values{1.5, -0.0, 2};
  EXPECT_EQ(dist::GatherToAll(values), values);
  EXPECT_EQ(dist::GatherToRoot(values), values);
}

}  // namespace
}  // namespace koopctl
