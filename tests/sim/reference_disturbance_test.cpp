#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "koopctl/core/error.hpp"
#include "koopctl/sim/disturbance.hpp"
#include "koopctl/sim/reference.hpp"

namespace koopctl::sim {
namespace {

TEST(ReferenceTest, SineDerivativesMatchCentralDifferences) {
  const SineReference r(Vec2(1.0, 0.5), Vec2(1.0, 2.0), Vec2(0.0, 0.3), Vec2(0.0, -0.2));
  const double t = 1.7, h = 1e-5;
  const auto a = r.Eval(t - h), b = r.Eval(t + h), c = r.Eval(t);
  EXPECT_NEAR(c.q[0], std::sin(t), 1e-15);
  // Central differences at h = 1e-5: truncation ~h² ~ 1e-10.
  EXPECT_NEAR((c.dq - (b.q - a.q) / (2 * h)).norm(), 0.0, 1e-8);
  EXPECT_NEAR((c.ddq - (b.dq - a.dq) / (2 * h)).norm(), 0.0, 1e-8);
}

TEST(ReferenceTest, PiecewiseLinearInterpolatesAndHolds) {
  const PiecewiseLinearReference r({0.0, 1.0, 3.0}, {Vec2(0, 0), Vec2(1, -1), Vec2(2, 0)});
  EXPECT_EQ(r.Eval(-1).q, Vec2(0, 0));
  EXPECT_NEAR((r.Eval(0.5).q - Vec2(0.5, -0.5)).norm(), 0, 1e-15);
  EXPECT_NEAR((r.Eval(2.0).q - Vec2(1.5, -0.5)).norm(), 0, 1e-15);
  EXPECT_NEAR((r.Eval(2.0).dq - Vec2(0.5, 0.5)).norm(), 0, 1e-15);
  EXPECT_EQ(r.Eval(5).q, Vec2(2, 0));
  EXPECT_EQ(r.Eval(5).dq, Vec2(0, 0));
  EXPECT_THROW(PiecewiseLinearReference({0.0, 0.0}, {Vec2(0, 0), Vec2(1, 1)}), InputError);
}

TEST(DisturbanceTest, NoiseIsSeededAndHasTheRequestedSpread) {
  const BandLimitedNoise a(Vec2(2.0, 0.5), 20.0, 64, 7), b(Vec2(2.0, 0.5), 20.0, 64, 7),
      c(Vec2(2.0, 0.5), 20.0, 64, 8);
  EXPECT_EQ(a.Eval(1.234), b.Eval(1.234));
  EXPECT_NE(a.Eval(1.234), c.Eval(1.234));
  // Mean square over a whole period of the lowest frequency (2π / (20/64) s) is exactly σ²·(n/2)·(2/n).
  const double period = 2 * std::numbers::pi / (20.0 / 64);
  const int n = 200000;
  Vec2 mean_square = Vec2::Zero();
  for (int k = 0; k < n; ++k) mean_square += a.Eval(period * k / n).cwiseAbs2() / n;
  EXPECT_NEAR(std::sqrt(mean_square[0]), 2.0, 1e-6);
  EXPECT_NEAR(std::sqrt(mean_square[1]), 0.5, 1e-6);
}

TEST(DisturbanceTest, StepAndSine) {
  const StepDisturbance step(1.0, Vec2(3, -1));
  EXPECT_EQ(step.Eval(0.999), Vec2(0, 0));
  EXPECT_EQ(step.Eval(1.0), Vec2(3, -1));
  const SineDisturbance sine(Vec2(2, 1), Vec2(3, 1), Vec2(0, 0));
  EXPECT_NEAR(sine.Eval(0.5)[0], 2 * std::sin(1.5), 1e-15);
}

}  // namespace
}  // namespace koopctl::sim
