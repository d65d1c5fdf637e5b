// The NLopt wrapper on objectives with a known minimum (no simulator): bounds, log space,
// history, seeding, options parsing.

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "koopctl/core/error.hpp"
#include "koopctl/tune/tuner.hpp"

namespace koopctl {
namespace {

tune::TuningOptions Options(const std::string& algorithm, long budget, std::vector<tune::Parameter> parameters) {
  tune::TuningOptions o;
  o.algorithms = {algorithm};
  o.budget = budget;
  o.xtol_rel = 1e-8;
  o.parameters = std::move(parameters);
  o.location = "test: tuning";
  return o;
}

// Minimum at (7, 0.3): a log-space gain and a linear parameter.
double Bowl(const std::vector<double>& v) {
  return std::pow(std::log(v[0] / 7.0), 2) + 10 * std::pow(v[1] - 0.3, 2);
}

TEST(Tuner, FindsAKnownMinimumInLogSpace) {
  for (const std::string algorithm : {"LN_BOBYQA", "LN_NELDERMEAD", "LN_SBPLX", "LN_COBYLA"}) {
    const auto o = Options(algorithm, 400, {{"kp", {}, 1, 500, true, {}}, {"mu", {}, 0.1, 0.9, false, {}}});
    const tune::TuneSummary s = tune::Minimize(o, {40, 0.75}, Bowl);
    // Local methods on a smooth bowl: 1e-3 relative on the gain is far above xtol_rel = 1e-8 and
    // far below any difference that matters.
    EXPECT_NEAR(s.best_values[0], 7.0, 7e-3) << algorithm;
    EXPECT_NEAR(s.best_values[1], 0.3, 1e-3) << algorithm;
    EXPECT_LE(s.evaluations, 400) << algorithm;
    EXPECT_EQ(static_cast<long>(s.history.size()), s.evaluations) << algorithm;
    EXPECT_TRUE(s.usable) << algorithm << ": " << s.status;
    EXPECT_EQ(s.initial_cost, Bowl({40, 0.75}));
  }
}

TEST(Tuner, StaysInBoundsAndHonoursTheBudget) {
  // The unconstrained minimum (7) lies below the box [10, 20]: the answer is the bound.
  const auto o = Options("LN_BOBYQA", 30, {{"kp", {}, 10, 20, true, {}}, {"mu", {}, 0.1, 0.9, false, {}}});
  const tune::TuneSummary s = tune::Minimize(o, {15, 0.5}, Bowl);
  EXPECT_LE(s.evaluations, 30);
  for (const auto& e : s.history) {
    EXPECT_GE(e.values[0], 10);
    EXPECT_LE(e.values[0], 20);
  }
  EXPECT_NEAR(s.best_values[0], 10, 1e-3);  // converges onto the active bound
}

TEST(Tuner, SeedRepeatsStochasticRunsExactly) {
  const auto run = [](std::uint64_t seed) {
    auto o = Options("GN_CRS2_LM", 60, {{"kp", {}, 1, 500, true, {}}, {"mu", {}, 0.1, 0.9, false, {}}});
    o.seed = seed;
    return tune::Minimize(o, {40, 0.75}, Bowl);
  };
  const auto a = run(1), b = run(1), c = run(2);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (size_t i = 0; i < a.history.size(); ++i) EXPECT_EQ(a.history[i].values, b.history[i].values);
  bool differs = a.history.size() != c.history.size();
  for (size_t i = 0; !differs && i < a.history.size(); ++i) differs = a.history[i].values != c.history[i].values;
  EXPECT_TRUE(differs);
}

TEST(Tuner, ObjectiveExceptionsPassThrough) {
  const auto o = Options("LN_SBPLX", 20, {{"kp", {}, 1, 500, true, {}}});
  int calls = 0;
  const auto objective = [&](const std::vector<double>&) -> double {
    if (++calls == 3) throw RunError("simulator failed");
    return 1.0;
  };
  EXPECT_THROW(tune::Minimize(o, {40}, objective), RunError);
}

TEST(Tuner, ReadsABlockAndRejectsBadOnes) {
  const Json good = Json::parse(R"({"algorithm": "GN_DIRECT_L", "budget": 12, "seed": 3,
      "parameters": [{"key": "kp", "joint": 1, "lower": 1, "upper": 100, "log": true}]})");
  ConfigNode node(good, "p.json", "tuning.pid");
  const auto o = tune::TuningOptions::FromConfig(node);
  EXPECT_EQ(o.algorithms, std::vector<std::string>{"GN_DIRECT_L"});
  EXPECT_EQ(o.budget, 12);
  EXPECT_EQ(o.seed, 3u);
  EXPECT_EQ(o.parameters[0].Label(), "kp[1]");

  const auto message = [](const std::string& text) {
    const Json bad = Json::parse(text);
    ConfigNode n(bad, "p.json", "tuning.pid");
    try {
      tune::TuningOptions::FromConfig(n);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(R"({"algorithm": "LN_BOBYQ", "parameters": [{"key": "kp", "lower": 1, "upper": 2}]})")
                .find("p.json: tuning.pid.algorithm: unsupported algorithm \"LN_BOBYQ\" (did you mean \"LN_BOBYQA\"?)"),
            std::string::npos);
  EXPECT_NE(message(R"({"parameters": [{"key": "kp", "lower": 5, "upper": 5}]})")
                .find("p.json: tuning.pid.parameters[0].lower: expected lower < upper"),
            std::string::npos);
  EXPECT_NE(message(R"({"parameters": [{"key": "kp", "lower": 0, "upper": 5, "log": true}]})")
                .find("needs lower > 0"),
            std::string::npos);
  EXPECT_NE(message(R"({"parameters": [{"key": "kp", "lower": 1, "upper": 5}, {"key": "kp", "joint": 0, "lower": 1, "upper": 5}]})")
                .find("overlaps"),
            std::string::npos);
  EXPECT_NE(message(R"({"parameters": [{"key": "kp", "lower": 1, "upper": 5, "lg": true}]})")
                .find("parameters[0].lg: unknown key (did you mean \"log\"?)"),
            std::string::npos);
}

}  // namespace
}  // namespace koopctl

namespace koopctl {
namespace {

// min (x - 3)² + (y - 1)² subject to x + y <= 2: the minimum lies on the line, at the projection
// of (3, 1): (2, 0), cost 2 (Lagrange: ∇J = λ ∇g gives x - 3 = y - 1).
tune::Point Disk(const std::vector<double>& v) {
  return {std::pow(v[0] - 3, 2) + std::pow(v[1] - 1, 2), {v[0] + v[1] - 2}};
}

std::vector<tune::Parameter> Plane() { return {{"x", {}, -5, 5, false, {}}, {"y", {}, -5, 5, false, {}}}; }

tune::TuningOptions Constrained(const std::vector<std::string>& chain, long budget) {
  tune::TuningOptions o;
  o.algorithms = chain;
  o.budget = budget;
  o.xtol_rel = 1e-10;
  o.parameters = Plane();
  o.constraints = {tune::Constraint{"x_plus_y", {}, 2, {}}};
  o.location = "test: tuning";
  return o;
}

TEST(TunerConstraints, ConstrainedMinimumOnTheBoundary) {
  for (const std::string algorithm : {"LN_COBYLA", "AUGLAG:LN_BOBYQA"}) {
    const tune::TuneSummary s = tune::Minimize(Constrained({algorithm}, 600), {-1, -1}, Disk);
    // Local methods to xtol 1e-10 on a smooth problem: 1e-4 is far above their accuracy and far
    // below the distance to the unconstrained minimum (3, 1).
    EXPECT_NEAR(s.best_values[0], 2, 1e-4) << algorithm;
    EXPECT_NEAR(s.best_values[1], 0, 1e-4) << algorithm;
    EXPECT_TRUE(s.best_feasible) << algorithm;
    EXPECT_LE(s.best_g[0], 0) << algorithm;
    EXPECT_NEAR(s.best_cost, 2, 1e-4) << algorithm;
    EXPECT_NE(s.status, "INFEASIBLE");
    // Every history entry carries its constraint value, and the best is the lowest feasible one.
    double lowest = 1e300;
    for (const auto& e : s.history) {
      ASSERT_EQ(e.g.size(), 1u);
      if (e.g[0] <= 0) lowest = std::min(lowest, e.cost);
    }
    EXPECT_EQ(lowest, s.best_cost) << algorithm;
  }
  // A stochastic global method: ISRES gets near the boundary optimum with a seed.
  auto o = Constrained({"GN_ISRES"}, 3000);
  o.seed = 4;
  const tune::TuneSummary s = tune::Minimize(o, {-1, -1}, Disk);
  EXPECT_TRUE(s.best_feasible);
  EXPECT_LT(s.best_cost, 2.1);  // ISRES is a random search: 5% above the optimum 2 shows it found the face
}

TEST(TunerConstraints, AnInfeasibleProblemIsReportedAsSuch) {
  // x + y <= -20 cannot hold in the box [-5, 5]²: the least violation is at (-5, -5), g = 10.
  const auto impossible = [](const std::vector<double>& v) {
    return tune::Point{std::pow(v[0] - 3, 2), {v[0] + v[1] + 20}};
  };
  const tune::TuneSummary s = tune::Minimize(Constrained({"LN_COBYLA"}, 300), {0, 0}, impossible);
  EXPECT_FALSE(s.best_feasible);
  EXPECT_FALSE(s.initial_feasible);
  EXPECT_EQ(s.status, "INFEASIBLE");
  EXPECT_NE(s.message.find("no point met every constraint"), std::string::npos);
  EXPECT_NEAR(s.best_g[0], 10, 1e-3);  // the smallest violation, not the lowest cost
  EXPECT_TRUE(s.usable);
}

TEST(TunerConstraints, ConstraintsNeedAnAlgorithmThatTakesThem) {
  auto o = Constrained({"LN_BOBYQA"}, 10);
  try {
    o.Validate();
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("test: tuning.algorithm: LN_BOBYQA cannot take the 1 constraint(s)"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("\"AUGLAG:LN_BOBYQA\""), std::string::npos);
  }
  o.algorithms = {"GN_DIRECT_L", "LN_COBYLA"};
  EXPECT_THROW(o.Validate(), InputError);  // the global stage cannot
  o.algorithms = {"AUGLAG:GN_DIRECT_L", "LN_COBYLA"};
  EXPECT_NO_THROW(o.Validate());
}

// Two wells: a shallow one at x = -3 (cost 1) and the global one at x = 3 (cost 0).
double TwoWells(const std::vector<double>& v) {
  const double x = v[0];
  return std::min(std::pow(x + 3, 2) + 1, std::pow(x - 3, 2));
}

TEST(TunerChains, BudgetSplitAndStagesContinueFromTheBest) {
  tune::TuningOptions o;
  o.algorithms = {"GN_DIRECT_L", "LN_BOBYQA"};
  o.budget_split = {0.25, 0.75};
  o.budget = 80;
  o.xtol_rel = 1e-10;
  o.parameters = {{"x", {}, -5, 5, false, {}}};
  o.location = "test: tuning";
  EXPECT_EQ(o.StageBudgets(), (std::vector<long>{20, 60}));
  // From x = -3 a local method alone stays in the shallow well; DIRECT finds the deep one first.
  const tune::TuneSummary s = tune::Minimize(o, {-3}, TwoWells);
  ASSERT_EQ(s.stages.size(), 2u);
  EXPECT_LE(s.stages[0].evaluations, 20 + 1);  // DIRECT may overshoot maxeval by one call
  EXPECT_NEAR(s.best_values[0], 3, 1e-4);
  for (size_t i = 0; i < s.history.size(); ++i) {
    EXPECT_EQ(s.history[i].stage, i < static_cast<size_t>(s.stages[0].evaluations) ? 0 : 1) << i;
  }
  tune::TuningOptions local = o;
  local.algorithms = {"LN_BOBYQA"};
  local.budget_split.clear();
  EXPECT_NEAR(tune::Minimize(local, {-3}, TwoWells).best_values[0], -3, 1e-3);  // the chain mattered
}

TEST(TunerChains, MultistartFromSeededPointsFindsTheDeepWell) {
  tune::TuningOptions o;
  o.algorithms = {"LN_BOBYQA"};
  o.starts = 6;
  o.budget = 120;
  o.seed = 3;
  o.xtol_rel = 1e-10;
  o.parameters = {{"x", {}, -5, 5, false, {}}};
  o.location = "test: tuning";
  const tune::TuneSummary s = tune::Minimize(o, {-3}, TwoWells);
  ASSERT_EQ(s.stages.size(), 1u);
  EXPECT_EQ(s.stages[0].starts, 6);
  EXPECT_NEAR(s.best_values[0], 3, 1e-4);
  // Start 0 continues from the initial point; the others begin elsewhere.
  std::set<int> starts;
  for (const auto& e : s.history) starts.insert(e.start);
  EXPECT_EQ(starts.size(), 6u);
  // Same seed, same history; another seed draws other starts.
  const tune::TuneSummary again = tune::Minimize(o, {-3}, TwoWells);
  ASSERT_EQ(again.history.size(), s.history.size());
  for (size_t i = 0; i < s.history.size(); ++i) EXPECT_EQ(again.history[i].values, s.history[i].values);
  o.seed = 4;
  const tune::TuneSummary other = tune::Minimize(o, {-3}, TwoWells);
  EXPECT_NE(other.history.back().values, s.history.back().values);
}

}  // namespace
}  // namespace koopctl
