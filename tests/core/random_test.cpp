// core/random.hpp: draws defined by koopctl, not by the standard library's distributions.

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "koopctl/core/random.hpp"

namespace koopctl {
namespace {

TEST(random, EngineIsTheStandardsMt19937_64) {
  // [rand.predef]: the 10000th consecutive draw of a default-constructed mt19937_64 is
  // 9981545732273789042; Rng draws from that engine's raw output, so its numbers are the same
  // with every standard library.
  std::mt19937_64 engine;
  for (int i = 1; i < 10000; ++i) engine();
  EXPECT_EQ(engine(), 9981545732273789042ULL);
  Rng rng(std::mt19937_64::default_seed);
  for (int i = 1; i < 10000; ++i) rng.Bits();
  EXPECT_EQ(rng.Bits(), 9981545732273789042ULL);
}

TEST(random, BelowIsRawBitsModuloNWithRejection) {
  // Below(n) is bits % n for raw draws under the largest multiple of n: for n = 6 every raw draw
  // is accepted except the top 2^64 mod 6 = 4 values, so it must equal bits % 6 draw for draw.
  Rng a(42), b(42);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(a.Below(6), b.Bits() % 6);
}

TEST(random, BelowCoversItsRangeUniformly) {
  Rng rng(7);
  const int n = 10, draws = 100000;
  std::vector<int> count(n, 0);
  for (int i = 0; i < draws; ++i) {
    const auto k = rng.Below(n);
    ASSERT_LT(k, static_cast<std::uint64_t>(n));
    ++count[k];
  }
  // Chi-square with 9 degrees of freedom: P(X > 27.9) = 0.001, so a fair generator fails this
  // one time in a thousand seeds; this seed is fixed.
  double chi2 = 0;
  for (int c : count) chi2 += (c - draws / n) * double(c - draws / n) / (draws / n);
  EXPECT_LT(chi2, 27.9);
  EXPECT_EQ(Rng(3).Below(1), 0u);
}

TEST(random, SubSeedStreamsDiffer) {
  // Neighbouring streams and neighbouring seeds must not share draws (the old `seed + 7919 i`
  // made seed s, stream 1 equal to seed s + 7919, stream 0).
  EXPECT_NE(SubSeed(0, 1), SubSeed(7919, 0));
  EXPECT_NE(SubSeed(1, 0), SubSeed(0, 1));
  EXPECT_NE(Rng(SubSeed(5, 0)).Bits(), Rng(SubSeed(5, 1)).Bits());
}

}  // namespace
}  // namespace koopctl
