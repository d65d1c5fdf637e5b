// The NLopt wrapper on objectives with a known minimum (no simulator): bounds, log space,
// history, seeding, options parsing.

#include <gtest/gtest.h>

#include <cmath>

#include "koopctl/core/error.hpp"
#include "koopctl/tune/tuner.hpp"

namespace koopctl {
namespace {

tune::TuningOptions Options(const std::string& algorithm, long budget, std::vector<tune::Parameter> parameters) {
  tune::TuningOptions o;
  o.algorithm = algorithm;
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
  EXPECT_EQ(o.algorithm, "GN_DIRECT_L");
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
