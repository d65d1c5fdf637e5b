#include "koopctl/control/controllers/fosmc.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "koopctl/model/two_link_arm.hpp"
#include "koopctl/report/metrics.hpp"
#include "koopctl/sim/simulation.hpp"

namespace koopctl::control {
namespace {

const sim::SineReference kPaperReference(Vec2::Ones(), Vec2::Ones(), Vec2::Zero(), Vec2::Zero());
const sim::InitialState kPaperStart{Vec2(M_PI / 2, M_PI / 4), Vec2::Zero()};

struct FosmcRun {
  sim::SimResult result;
  report::Metrics metrics;
  std::vector<double> t;
  std::vector<Vec2> s;
};

FosmcRun RunFosmc(const FosmcParams& p, double period, double t_final, const sim::InitialState& x0) {
  const auto arm = std::make_shared<model::TwoLinkArm>();
  Fosmc fosmc(p, arm, period);
  sim::SimOptions o;
  o.t_final = t_final;
  o.control_period = period;
  FosmcRun run;
  report::MetricsAccumulator metrics;
  run.result = sim::Simulate(*arm, fosmc, kPaperReference, sim::NoDisturbance(), x0, o,
                             {metrics.AsObserver(), [&](const sim::Sample& s) {
                                run.t.push_back(s.t);
                                run.s.emplace_back(s.signals[0], s.signals[1]);
                              }});
  run.metrics = metrics.Result();
  return run;
}

FosmcParams FastParams() {
  FosmcParams p;  // the paper's gains: α = 10, β = 5, μ = 0.75, K_r = 10
  p.fractional.method = fractional::Method::kFast;
  p.fractional.max_samples = 200'001;
  return p;
}

TEST(FosmcTest, CorrectedLawMakesTheSurfaceDecayAtRateKr) {
  // With the exact nominal model and RL operators on e (e(0) = 0 here), the corrected law gives
  // ṡ = -K_r s, so s(t) = s(t0) exp(-K_r (t - t0)) after the first sample.
  FosmcParams p = FastParams();
  p.kr = Vec2::Constant(2.0);
  p.derivative_form = p.integral_form = fractional::Form::kRiemannLiouville;
  const sim::InitialState on_reference{Vec2::Zero(), Vec2(0.2, -0.3)};  // e(0) = 0, ė(0) ≠ 0
  const FosmcRun run = RunFosmc(p, 1e-4, 1.5, on_reference);
  ASSERT_EQ(run.result.status, sim::SimStatus::kOk);
  const size_t a = 5000, b = 15000;  // t = 0.5 s and 1.5 s
  for (int i = 0; i < 2; ++i) {
    const double ratio = run.s[b][i] / run.s[a][i];
    // GL sums are first order in T = 1e-4: the decay rate is off by O(T) relative.
    EXPECT_NEAR(ratio, std::exp(-2.0 * (run.t[b] - run.t[a])), 2e-3) << "joint " << i;
  }
  p.variant = FosmcParams::Variant::kPaper;
  const FosmcRun paper = RunFosmc(p, 1e-4, 1.5, on_reference);
  EXPECT_GT(std::abs(paper.s[b][0] / paper.s[a][0] - std::exp(-2.0)), 0.05)
      << "the printed law (spurious μ, flipped β sign) does not give ṡ = -K_r s";
}

TEST(FosmcTest, PaperProblemAtATenthOfAMillisecondMatchesTheNotes) {
  // PAPER_NOTES (independent implementation, full memory): Caputo derivative terms, RL integral,
  // T = 0.1 ms, 20 s: IAE summed over the joints 6.35, peak |τ| 34.3 N·m.
  const FosmcRun run = RunFosmc(FastParams(), 1e-4, 20.0, kPaperStart);
  ASSERT_EQ(run.result.status, sim::SimStatus::kOk);
  EXPECT_NEAR(run.metrics.iae.sum(), 6.35, 0.01);  // the notes quote three digits
  EXPECT_NEAR(run.metrics.max_abs_torque.maxCoeff(), 34.3, 0.05);
  // It converges: the last second's error is a few percent of the initial π/2.
  double late = 0;
  for (size_t k = 0; k < run.t.size(); ++k) {
    if (run.t[k] >= 19) late = std::max(late, std::abs(run.s[k][0]));
  }
  EXPECT_LT(run.metrics.error_at.at(4.0).norm(), 0.5);
  EXPECT_LT(late, 1.0);
}

TEST(FosmcTest, DivergesAtOneMillisecond) {
  // The GL feed-through α T^-μ ė makes the sampled loop unstable above about 0.17 ms.
  FosmcParams p = FastParams();
  p.fractional.max_samples = 20'001;
  const FosmcRun run = RunFosmc(p, 1e-3, 20.0, kPaperStart);
  EXPECT_EQ(run.result.status, sim::SimStatus::kDiverged);
  EXPECT_LT(run.result.t_end, 1.0);
}

TEST(FosmcTest, ResetRepeatsARunAndCloneContinuesIt) {
  const auto arm = std::make_shared<model::TwoLinkArm>();
  Fosmc a(FastParams(), arm, 1e-4);
  ControlInput in{0.0, Vec2(0.1, 0.2), Vec2(0.0, 0.1), Vec2(0.3, 0.3), Vec2(1, 1), Vec2(0, 0)};
  std::vector<Vec2> first;
  for (int k = 0; k < 50; ++k) {
    in.t = k * 1e-4;
    in.q[0] += 1e-4;
    first.push_back(a.Compute(in));
  }
  auto b = a.Clone();
  in.t += 1e-4;
  EXPECT_EQ(a.Compute(in), b->Compute(in));
  a.Reset();
  in.q = Vec2(0.1, 0.2);
  for (int k = 0; k < 50; ++k) {
    in.t = k * 1e-4;
    in.q[0] += 1e-4;
    EXPECT_EQ(a.Compute(in), first[k]);
  }
}

}  // namespace
}  // namespace koopctl::control
