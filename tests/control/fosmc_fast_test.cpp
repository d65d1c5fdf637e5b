// Closed-loop proof that the fast fractional operators may stand in for the exact ones in FOSMC:
// the paper's problem (problems/paper_2dof.json) over 5 s at T = 0.1 ms, fast against exact, every
// control sample. Timings are not asserted here; they live in tests/bench/sim_bench.cpp.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "koopctl/control/controllers/fosmc.hpp"
#include "koopctl/io/problem.hpp"
#include "koopctl/sim/simulation.hpp"

namespace koopctl::control {
namespace {

struct ClosedLoopRun {
  sim::SimResult result;
  std::vector<Vec2> q;
};

ClosedLoopRun RunPaperFosmc(const std::string& method) {
  io::LoadOptions load;
  load.only = {"fosmc"};
  io::Problem problem = io::LoadProblem(
      std::string(KOOPCTL_SOURCE_DIR) + "/problems/paper_2dof.json",
      {"simulation.t_final=5", "simulation.control_period=1e-4",
       "controllers.fosmc.fractional.method=" + method},
      load);
  ClosedLoopRun run;
  run.q.reserve(static_cast<std::size_t>(problem.simulation.samples()) + 1);
  run.result = sim::Simulate(*problem.plant, *problem.controllers.at(0).controller,
                             *problem.reference, *problem.disturbance, problem.initial_state,
                             problem.simulation, {[&](const sim::Sample& s) { run.q.push_back(s.q); }});
  return run;
}

TEST(FosmcFastTest, FastTrajectoryMatchesExactOverFiveSecondsOfThePaperProblem) {
  const ClosedLoopRun exact = RunPaperFosmc("exact");
  const ClosedLoopRun fast = RunPaperFosmc("fast");
  ASSERT_EQ(exact.result.status, sim::SimStatus::kOk) << exact.result.message;
  ASSERT_EQ(fast.result.status, sim::SimStatus::kOk) << fast.result.message;
  ASSERT_EQ(exact.q.size(), 50'001u);
  ASSERT_EQ(fast.q.size(), exact.q.size());
  double worst = 0;
  std::size_t worst_at = 0;
  for (std::size_t k = 0; k < exact.q.size(); ++k) {
    const double d = (fast.q[k] - exact.q[k]).cwiseAbs().maxCoeff();
    if (d > worst) {
      worst = d;
      worst_at = k;
    }
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", worst);
  RecordProperty("max_abs_q_gap_rad", text);
  // 1e-6 rad: the acceptance bound. The weights are compressed to 1e-10 relative, and
  // the loop contracts the surface (ṡ = -K_r s): the measured gap is 5e-11 rad.
  EXPECT_LT(worst, 1e-6) << "at sample " << worst_at;
}

TEST(FosmcFastTest, FastIsTheDefaultMethod) {
  EXPECT_EQ(FosmcParams{}.fractional.method, fractional::Method::kFast);
}

}  // namespace
}  // namespace koopctl::control
