// The cost of tune/cost.hpp, checked against the metrics of an independent RunController call.

#include <gtest/gtest.h>

#include "koopctl/app/commands.hpp"
#include "koopctl/tune/evaluator.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/io/problem.hpp"
#include "koopctl/tune/cost.hpp"
#include "tune_pid_problem.hpp"

namespace koopctl {
namespace {

using testing::kTunePidProblem;

double Sum(const Json& pair) { return pair[0].get<double>() + pair[1].get<double>(); }

// One run of the problem's pid with the given gains, through the plain simulate path.
Json RunPid(const std::vector<std::string>& overrides) {
  io::Problem p = io::LoadProblem(kTunePidProblem, overrides, {.only = {"pid"}, .build_model = nullptr});
  return app::RunController(p, p.controllers.front()).summary;
}

TEST(Cost, DefaultsAndUnknownKey) {
  const Json empty = Json::object();
  ConfigNode node(empty, "f.json", "cost");
  const tune::CostOptions o = tune::CostOptions::FromConfig(node);
  EXPECT_EQ(o.tracking, "ise");
  EXPECT_EQ(o.w_tracking, 1);
  EXPECT_EQ(o.w_effort, 1e-4);
  EXPECT_EQ(o.w_variation, 0);
  EXPECT_EQ(o.divergence_penalty, 1e6);
  const Json bad = {{"w_efort", 1}};
  ConfigNode bad_node(bad, "f.json", "cost");
  try {
    tune::CostOptions::FromConfig(bad_node);
    FAIL() << "accepted an unknown key";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cost.w_efort: unknown key (did you mean \"w_effort\"?)"), std::string::npos)
        << e.what();
  }
}

TEST(Cost, TermsEqualTheRunMetrics) {
  // ITAE and a chattering weight, so that every term is exercised.
  const std::vector<std::string> cost = {"cost.tracking=itae", "cost.w_effort=2e-4", "cost.w_variation=0.01"};
  const tune::TuningProblem t = tune::TuningProblem::Load({kTunePidProblem, "pid", std::nullopt, std::nullopt, cost});
  const std::vector<double> gains{55.5, 3.25, 12.0};
  const tune::TuningProblem::Evaluation e = t.Evaluate(gains);

  std::vector<std::string> overrides = cost;
  overrides.insert(overrides.end(), {"controllers.pid.kp=[55.5,55.5]", "controllers.pid.ki=[3.25,3.25]",
                                     "controllers.pid.kd=[12,12]"});
  const Json run = RunPid(overrides);
  ASSERT_EQ(run["status"], "ok");
  const Json& m = run["metrics"];
  const double tracking = Sum(m["itae"]), effort = 2e-4 * Sum(m["effort"]);
  const double variation = 0.01 * Sum(m["torque_variation"]);
  ASSERT_EQ(e.scenarios.size(), 1u);
  // Same simulation, same arithmetic order: the values agree to the last bit but for the sum's
  // association; 1e-14 relative covers that.
  EXPECT_NEAR(e.scenarios[0].tracking_cost, tracking, 1e-14 * tracking);
  EXPECT_NEAR(e.scenarios[0].effort_cost, effort, 1e-14 * effort);
  EXPECT_NEAR(e.scenarios[0].variation_cost, variation, 1e-14 * variation);
  EXPECT_NEAR(e.cost, tracking + effort + variation, 1e-14 * e.cost);
  EXPECT_GT(variation, 1e-3 * e.cost);  // the variation term is not negligible, so it was tested
}

TEST(Cost, ScenariosAreWeightedAndSummed) {
  const std::vector<std::string> set = {
      R"(scenarios=[{"name":"nominal"},{"name":"payload","weight":0.5,"set":["plant.m2=1.5"]}])"};
  const tune::TuningProblem t = tune::TuningProblem::Load({kTunePidProblem, "pid", std::nullopt, std::nullopt, set});
  const tune::TuningProblem::Evaluation e = t.Evaluate(t.initial());
  ASSERT_EQ(e.scenarios.size(), 2u);
  const Json nominal = RunPid({}), payload = RunPid({"plant.m2=1.5"});
  const double j0 = Sum(nominal["metrics"]["ise"]) + 1e-4 * Sum(nominal["metrics"]["effort"]);
  const double j1 = Sum(payload["metrics"]["ise"]) + 1e-4 * Sum(payload["metrics"]["effort"]);
  EXPECT_NE(j0, j1);  // the payload changes the run, so the scenario override took effect
  EXPECT_NEAR(e.cost, j0 + 0.5 * j1, 1e-14 * e.cost);  // association of the sum only
}

TEST(Cost, DivergenceIsPenalisedWithASlope) {
  tune::CostOptions o;
  const Json metrics = {{"ise", {1, 1}}, {"iae", {1, 1}}, {"itae", {1, 1}}, {"effort", {1, 1}},
                        {"torque_variation", {1, 1}}};
  const Json early = {{"status", "diverged"}, {"t_end", 2.5}, {"metrics", metrics}};
  const Json late = {{"status", "diverged"}, {"t_end", 7.5}, {"metrics", metrics}};
  EXPECT_DOUBLE_EQ(tune::EvaluateRunCost(o, early, 10).cost, 1e6 * 1.75);
  EXPECT_DOUBLE_EQ(tune::EvaluateRunCost(o, late, 10).cost, 1e6 * 1.25);
  // A finite run is never worse than a diverged one with these weights.
  const Json ok = {{"status", "ok"}, {"t_end", 10}, {"metrics", metrics}};
  EXPECT_DOUBLE_EQ(tune::EvaluateRunCost(o, ok, 10).cost, 2 + 2e-4);
}

TEST(Cost, DivergingScenarioIsAResultNotACrash) {
  // FOSMC sampled at 1 ms diverges (docs/paper_notes.md: the GL feed-through is unstable above
  // ~0.17 ms).
  const std::vector<std::string> set = {
      R"(scenarios=[{"name":"fine"},{"name":"coarse","set":["simulation.control_period=1e-3"]}])",
      "tuning.fosmc.set=[\"simulation.control_period=1e-4\",\"simulation.t_final=2\"]"};
  const tune::TuningProblem t = tune::TuningProblem::Load({kTunePidProblem, "fosmc", std::nullopt, std::nullopt, set});
  const tune::TuningProblem::Evaluation e = t.Evaluate(t.initial());
  ASSERT_EQ(e.scenarios.size(), 2u);
  EXPECT_EQ(e.scenarios[0].status, "ok");
  EXPECT_EQ(e.scenarios[1].status, "diverged");
  EXPECT_LT(e.scenarios[1].t_end, 2.0);
  EXPECT_DOUBLE_EQ(e.scenarios[1].cost, 1e6 * (2 - e.scenarios[1].t_end / 2.0));
  EXPECT_LT(e.scenarios[0].cost, 1e3);  // the fine scenario's finite cost is far below the penalty
}

}  // namespace
}  // namespace koopctl
