#include "koopctl/report/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace koopctl::report {
namespace {

// Feeds e(t) = (sin t, 0) on [0, π] (reference sin t, q = 0) with torque τ = (2, -1) held.
Metrics SineErrorMetrics(long n) {
  MetricsAccumulator acc({std::numbers::pi / 2, 10.0});
  for (long k = 0; k <= n; ++k) {
    const double t = std::numbers::pi * k / n;
    sim::Sample s{t, Vec2::Zero(), Vec2::Zero(), Vec2(2, -1), Vec2(2, -1),
                  {Vec2(std::sin(t), 0), Vec2::Zero(), Vec2::Zero()}, {}};
    acc.Add(s);
  }
  return acc.Result();
}

TEST(MetricsTest, IntegralsMatchTheirAnalyticValues) {
  const Metrics m = SineErrorMetrics(20000);
  // Trapezoid rule with n = 2e4 on smooth integrands: error ~ π³/(12 n²) ~ 1e-9.
  EXPECT_NEAR(m.iae[0], 2.0, 1e-8);                      // ∫ sin
  EXPECT_NEAR(m.ise[0], std::numbers::pi / 2, 1e-8);     // ∫ sin²
  EXPECT_NEAR(m.itae[0], std::numbers::pi, 1e-8);        // ∫ t sin t
  EXPECT_NEAR(m.rmse[0], std::sqrt(0.5), 1e-8);
  EXPECT_NEAR(m.max_abs_error[0], 1.0, 1e-8);
  EXPECT_EQ(m.iae[1], 0.0);
  // Held torque: ∫τ² dt = τ² π exactly (up to rounding).
  EXPECT_NEAR(m.effort[0], 4 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(m.effort[1], std::numbers::pi, 1e-12);
  EXPECT_EQ(m.max_abs_torque, Vec2(2, 1));
  EXPECT_EQ(m.torque_variation, Vec2(0, 0));
  EXPECT_EQ(m.saturation_time, Vec2(0, 0));
  EXPECT_EQ(m.max_abs_commanded_torque, Vec2(2, 1));  // never clipped: the applied torque
  // error_at: interpolated at π/2 (a sample here); 10 s was never reached, so it is absent.
  ASSERT_EQ(m.error_at.count(std::numbers::pi / 2), 1u);
  EXPECT_NEAR(m.error_at.at(std::numbers::pi / 2)[0], 1.0, 1e-12);
  EXPECT_EQ(m.error_at.count(10.0), 0u);
  EXPECT_NEAR(m.duration, std::numbers::pi, 1e-15);
}

TEST(MetricsTest, TrapezoidErrorFallsAsTheSquareOfTheStep) {
  const double coarse = std::abs(SineErrorMetrics(100).iae[0] - 2.0);
  const double fine = std::abs(SineErrorMetrics(200).iae[0] - 2.0);
  EXPECT_NEAR(coarse / fine, 4.0, 0.05);
}

TEST(MetricsTest, SaturationAndVariation) {
  MetricsAccumulator acc(std::vector<double>{});
  const Vec2 taus[] = {Vec2(1, 0), Vec2(3, 0), Vec2(3, 0), Vec2(0, 0)};
  for (int k = 0; k < 4; ++k) {
    // The command exceeds the applied torque on joint 0 in samples 1 and 2 (clipped at 3).
    const Vec2 command = (k == 1 || k == 2) ? Vec2(5, 0) : taus[k];
    acc.Add({0.5 * k, Vec2::Zero(), Vec2::Zero(), taus[k], command,
             {Vec2::Zero(), Vec2::Zero(), Vec2::Zero()}, {}});
  }
  const Metrics m = acc.Result();
  EXPECT_EQ(m.torque_variation, Vec2(5, 0));  // |3-1| + 0 + |0-3|
  EXPECT_EQ(m.saturation_time, Vec2(1.0, 0));  // two held intervals of 0.5 s
  EXPECT_EQ(m.max_abs_commanded_torque, Vec2(5, 0));  // the command, not the clipped 3
  EXPECT_EQ(m.max_abs_torque, Vec2(3, 0));
  EXPECT_EQ(m.effort, Vec2(0.5 * (1 + 9 + 9), 0));
}

TEST(MetricsTest, SaturationAtTheLastSampleIsNotHeld) {
  // The final sample ends the run: its torque is never held, so a clip there adds no time.
  MetricsAccumulator acc(std::vector<double>{});
  acc.Add({0.0, Vec2::Zero(), Vec2::Zero(), Vec2(1, 1), Vec2(1, 1), {Vec2::Zero(), Vec2::Zero(), Vec2::Zero()}, {}});
  acc.Add({0.1, Vec2::Zero(), Vec2::Zero(), Vec2(1, 1), Vec2(9, -9), {Vec2::Zero(), Vec2::Zero(), Vec2::Zero()}, {}});
  const Metrics m = acc.Result();
  EXPECT_EQ(m.saturation_time, Vec2(0, 0));
  EXPECT_EQ(m.max_abs_commanded_torque, Vec2(9, 9));
}

TEST(MetricsTest, MaxErrorAfterATime) {
  // e(t) = (sin t, 0) on [0, π]: after t = 2 the largest |e| is sin 2 (sin falls past π/2);
  // after 1 it is the peak 1, at the sample t = π/2; a time never reached keeps 0.
  MetricsAccumulator acc({}, {1.0, 2.0, 10.0});
  const long n = 2000;
  for (long k = 0; k <= n; ++k) {
    const double t = std::numbers::pi * k / n;
    acc.Add({t, Vec2::Zero(), Vec2::Zero(), Vec2::Zero(), Vec2::Zero(), {Vec2(std::sin(t), 0), Vec2::Zero(), Vec2::Zero()}, {}});
  }
  const Metrics m = acc.Result();
  // The first sample at or after t = 2 lies within π/2000 of it: |sin' | <= 1 bounds the gap.
  EXPECT_NEAR(m.max_abs_error_after.at(2.0)[0], std::sin(2.0), std::numbers::pi / n);
  EXPECT_LE(m.max_abs_error_after.at(2.0)[0], std::sin(2.0));
  EXPECT_NEAR(m.max_abs_error_after.at(1.0)[0], 1.0, 1e-12);
  EXPECT_EQ(m.max_abs_error_after.at(10.0), Vec2(0, 0));
  EXPECT_TRUE(m.ToJson()["max_abs_error_after"].contains("2"));
}

TEST(MetricsTest, JsonUsesTheContractKeys) {
  const Json j = SineErrorMetrics(10).ToJson();
  for (const char* key : {"iae", "ise", "itae", "rmse", "max_abs_error", "effort", "max_abs_torque",
                          "torque_variation", "error_at", "max_abs_commanded_torque", "saturation_time",
                          "time_saturated"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["iae"].size(), 2u);
  EXPECT_TRUE(j["error_at"].contains("1.5707963267948966"));
}

}  // namespace
}  // namespace koopctl::report
