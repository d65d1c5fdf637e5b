// Each claim's `holds` follows its stated criterion: the criterion's threshold is probed on both
// sides with values constructed here, and the verdict's wording follows `holds`.

#include "koopctl/app/claims.hpp"
#include "koopctl/app/reproduce_steps.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace koopctl::app {
namespace {

RunNumbers Error4s(double e1, double e2 = 0) {
  RunNumbers r;
  r.e1_4s = e1;
  r.e2_4s = e2;
  return r;
}

RunNumbers Effort(double effort) {
  RunNumbers r;
  r.effort = effort;
  return r;
}

RunNumbers Oscillation(double per_second) {
  RunNumbers r;
  r.oscillation = per_second;
  return r;
}

// The verdict says "not" exactly when the claim does not hold (every verdict below is worded so).
void ExpectWordingFollowsHolds(const Claim& c) {
  const bool negative = c.verdict.find("not") != std::string::npos;
  EXPECT_EQ(negative, !c.holds) << c.id << ": " << c.verdict;
  EXPECT_FALSE(c.criterion.empty());
  EXPECT_TRUE(c.measured.is_object());
  const Json j = c.ToJson();
  for (const char* key : {"id", "claim", "criterion", "measured", "holds", "verdict"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["holds"].get<bool>(), c.holds);
}

TEST(ClaimsTest, PidErrorHoldsExactlyWithinHalfARadianPlusOrMinusATenth) {
  const RunNumbers other = Error4s(0.3);
  for (const auto& [e1, holds] : std::vector<std::pair<double, bool>>{
           {0.5, true}, {0.45, true}, {-0.55, true}, {0.599, true}, {0.401, true},
           {0.61, false}, {0.39, false}, {0.849, false}, {0.0, false}}) {
    const Claim c = PidError4s(Error4s(e1), other);
    EXPECT_EQ(c.holds, holds) << "e1(4 s) = " << e1;
    EXPECT_EQ(c.measured["e1_4s"].get<double>(), std::abs(e1));
    EXPECT_EQ(c.measured["e1_4s_other_output"].get<double>(), 0.3);
    ExpectWordingFollowsHolds(c);
  }
}

TEST(ClaimsTest, SamplingHoldsExactlyWhenStableAtOneMillisecond) {
  EXPECT_TRUE(FosmcSampling(1e-3, 1.002e-3).holds);
  EXPECT_TRUE(FosmcSampling(4e-3, 4.002e-3).holds);
  EXPECT_FALSE(FosmcSampling(0.999e-3, 1.001e-3).holds);
  EXPECT_FALSE(FosmcSampling(1.95e-4, 1.97e-4).holds);
  ExpectWordingFollowsHolds(FosmcSampling(1.95e-4, 1.97e-4));
  ExpectWordingFollowsHolds(FosmcSampling(2e-3, 2.002e-3));
}

TEST(ClaimsTest, EnergyHoldsExactlyWhenTheAppendixTermConservesEnergy) {
  EXPECT_FALSE(CoriolisEnergy(46.9, 2e-8).holds);
  EXPECT_TRUE(CoriolisEnergy(5e-7, 2e-8).holds);
  ExpectWordingFollowsHolds(CoriolisEnergy(46.9, 2e-8));
  ExpectWordingFollowsHolds(CoriolisEnergy(5e-7, 2e-8));
}

TEST(ClaimsTest, EffortHoldsExactlyAtHalfOfBothOthers) {
  EXPECT_TRUE(KfosmcEffort(Effort(100), Effort(100), Effort(50), Effort(1)).holds);
  EXPECT_FALSE(KfosmcEffort(Effort(100), Effort(100), Effort(50.1), Effort(1)).holds);
  EXPECT_FALSE(KfosmcEffort(Effort(1000), Effort(60), Effort(40), Effort(1)).holds);  // not half of FOSMC's
  ExpectWordingFollowsHolds(KfosmcEffort(Effort(100), Effort(100), Effort(50), Effort(1)));
  ExpectWordingFollowsHolds(KfosmcEffort(Effort(100), Effort(100), Effort(90), Effort(1)));
}

TEST(ClaimsTest, ZeroErrorHoldsOnTheArmWithinOneHundredthOfARadian) {
  EXPECT_TRUE(KfosmcZeroError(Error4s(0.009, -0.01), Error4s(0.5)).holds);
  EXPECT_FALSE(KfosmcZeroError(Error4s(0.009, -0.011), Error4s(0)).holds);  // model space does not count
  ExpectWordingFollowsHolds(KfosmcZeroError(Error4s(0.009, -0.01), Error4s(0.5)));
  ExpectWordingFollowsHolds(KfosmcZeroError(Error4s(0.3), Error4s(0)));
}

TEST(ClaimsTest, OscillationHoldsAtTwiceKfosmcAndTwiceTheReferenceRate) {
  const double floor = 2 / std::numbers::pi;
  EXPECT_TRUE(FosmcOscillation(Oscillation(0), Oscillation(10), Oscillation(5), Oscillation(0)).holds);
  EXPECT_FALSE(FosmcOscillation(Oscillation(0), Oscillation(10), Oscillation(5.1), Oscillation(0)).holds);
  EXPECT_FALSE(FosmcOscillation(Oscillation(0), Oscillation(0.99 * floor), Oscillation(0), Oscillation(0)).holds);
  EXPECT_TRUE(FosmcOscillation(Oscillation(0), Oscillation(floor), Oscillation(0), Oscillation(0)).holds);
  ExpectWordingFollowsHolds(FosmcOscillation(Oscillation(0), Oscillation(10), Oscillation(5), Oscillation(0)));
  ExpectWordingFollowsHolds(FosmcOscillation(Oscillation(0), Oscillation(0.1), Oscillation(0.1), Oscillation(0)));
}

TEST(ClaimsTest, SlidingHoldsWhenTheProblemsSurfaceStaysBelowOneThousandth) {
  EXPECT_TRUE(FosmcSliding(1e-3, 0.35, 2).holds);
  EXPECT_FALSE(FosmcSliding(1.1e-3, 0.35, 2).holds);
  ExpectWordingFollowsHolds(FosmcSliding(1e-5, 0.35, 2));
  ExpectWordingFollowsHolds(FosmcSliding(0.35, 0.35, 2));
}

// Beyond the paper (issue 21): the MPC's verdicts flip exactly at their criteria.
TEST(ClaimsTest, MpcWithinLimitHoldsOnlyWithoutSaturationAndAtMostTheLimit) {
  const std::vector<double> limit{50, 50};
  EXPECT_TRUE(MpcWithinLimit(limit, {0, 0}, {50, 12}).holds);  // at the limit exactly: not beyond it
  EXPECT_FALSE(MpcWithinLimit(limit, {0, 0}, {50.001, 12}).holds);
  EXPECT_FALSE(MpcWithinLimit(limit, {0, 1e-4}, {50, 12}).holds);
  EXPECT_FALSE(MpcWithinLimit({50, 10}, {0, 0}, {20, 12}).holds);  // per joint
  ExpectWordingFollowsHolds(MpcWithinLimit(limit, {0, 0}, {50, 12}));
  ExpectWordingFollowsHolds(MpcWithinLimit(limit, {0.02, 0}, {180, 12}));
  EXPECT_EQ(MpcWithinLimit(limit, {0, 0}, {49, 12}).measured["max_abs_commanded_torque"][0].get<double>(), 49);
}

TEST(ClaimsTest, MpcCostHoldsAtMostTheLowestTunedCost) {
  const std::vector<std::pair<std::string, double>> tuned{{"pid", 3.37}, {"fosmc", 2.59}, {"kfosmc", 2.54}};
  EXPECT_TRUE(MpcCost(2.54, tuned).holds);
  EXPECT_TRUE(MpcCost(2.38, tuned).holds);
  EXPECT_FALSE(MpcCost(2.55, tuned).holds);  // below PID and FOSMC is not enough
  const Claim c = MpcCost(2.85, tuned);
  EXPECT_NE(c.verdict.find("lowest: kfosmc"), std::string::npos) << c.verdict;
  EXPECT_EQ(c.measured["tuned"]["fosmc"].get<double>(), 2.59);
  ExpectWordingFollowsHolds(c);
  ExpectWordingFollowsHolds(MpcCost(2.38, tuned));
}

TEST(ClaimsTest, MpcMismatchHoldsAtMostFosmcsJointOneRmse) {
  EXPECT_TRUE(MpcMismatch(0.0025, 0.0088).holds);
  EXPECT_TRUE(MpcMismatch(0.0088, 0.0088).holds);
  EXPECT_FALSE(MpcMismatch(0.0089, 0.0088).holds);
  ExpectWordingFollowsHolds(MpcMismatch(0.0025, 0.0088));
  ExpectWordingFollowsHolds(MpcMismatch(0.01, 0.0088));
}

}  // namespace
}  // namespace koopctl::app
