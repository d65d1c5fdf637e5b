#include "koopctl/sim/integrators.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "koopctl/core/types.hpp"

namespace koopctl::sim {
namespace {

using Vec = Eigen::Vector2d;
// Harmonic oscillator ẍ = -x from (1, 0): x = cos t, ẋ = -sin t.
const auto kOscillator = [](double, const Vec& x) { return Vec(x[1], -x[0]); };

double Rk4Error(double h, double t_final) {
  Vec x(1, 0);
  const long n = std::lround(t_final / h);
  for (long k = 0; k < n; ++k) x = Rk4Step(kOscillator, k * h, x, h);
  return (x - Vec(std::cos(t_final), -std::sin(t_final))).norm();
}

TEST(IntegratorsTest, Rk4IsFourthOrder) {
  // Halving h divides the global error by 2^4 = 16; allow [14, 18] for higher-order terms.
  for (double h : {0.1, 0.05, 0.025}) {
    const double ratio = Rk4Error(h, 5.0) / Rk4Error(h / 2, 5.0);
    EXPECT_GT(ratio, 14.0) << "h = " << h;
    EXPECT_LT(ratio, 18.0) << "h = " << h;
  }
}

TEST(IntegratorsTest, DormandPrinceMeetsItsTolerance) {
  for (double rtol : {1e-6, 1e-9, 1e-12}) {
    Vec x(1, 0);
    DormandPrinceState state;
    ASSERT_TRUE(IntegrateDormandPrince(kOscillator, 0.0, 10.0, x, state, {rtol, rtol, 1e-14, 1000000}));
    // Error per unit step is controlled, the global error accumulates over ~10 time units.
    EXPECT_LT((x - Vec(std::cos(10.0), -std::sin(10.0))).norm(), 100 * rtol) << "rtol " << rtol;
    EXPECT_GT(state.steps, 0);
  }
}

TEST(IntegratorsTest, DormandPrinceStepsAcrossManyIntervalsLikeOneLongRun) {
  Vec a(1, 0), b(1, 0);
  DormandPrinceState sa, sb;
  const DormandPrinceOptions o{1e-10, 1e-10, 1e-14, 1000000};
  ASSERT_TRUE(IntegrateDormandPrince(kOscillator, 0.0, 4.0, a, sa, o));
  for (int k = 0; k < 400; ++k) {
    ASSERT_TRUE(IntegrateDormandPrince(kOscillator, k * 0.01, (k + 1) * 0.01, b, sb, o));
  }
  EXPECT_LT((a - b).norm(), 1e-8);  // both within ~1e-9 of the exact solution
}

TEST(IntegratorsTest, DormandPrinceReportsABlowUp) {
  // ẋ = x², x(0) = 1 blows up at t = 1.
  Eigen::Matrix<double, 1, 1> x;
  x << 1.0;
  DormandPrinceState state;
  const auto f = [](double, const Eigen::Matrix<double, 1, 1>& y) {
    return Eigen::Matrix<double, 1, 1>(y[0] * y[0]);
  };
  EXPECT_FALSE(IntegrateDormandPrince(f, 0.0, 2.0, x, state, {1e-8, 1e-8, 1e-12, 100000}));
}

}  // namespace
}  // namespace koopctl::sim
