// app::Tune on the simulator: improvement over the paper's gains, optimality of a one-gain
// problem against independent probes, and byte-exact repeatability.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "koopctl/app/tune.hpp"
#include "koopctl/core/random.hpp"
#include "koopctl/tune/evaluator.hpp"
#include "tune_pid_problem.hpp"

namespace koopctl {
namespace {

using testing::kTunePidProblem;

std::filesystem::path Scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("koopctl_tune_test_" + name);
  std::filesystem::remove_all(dir);
  return dir;
}

std::string Read(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Tune, BobyqaBeatsThePaperGains) {
  const auto out = Scratch("bobyqa");
  const Json r = app::Tune({kTunePidProblem, "pid", std::nullopt, std::nullopt, {}, out, std::nullopt, true});
  EXPECT_EQ(r["algorithm"], "LN_BOBYQA");
  EXPECT_EQ(r["parameters"][0]["initial"], 40.0);  // the paper's Kp is the starting point
  const double initial = r["initial"]["cost"], best = r["best"]["cost"];
  // Measured (NLopt 2.7.1): ISE + 1e-4 ∫τ² falls from 6.52 (paper gains 40, 10, 20) to 1.765
  // (kp 273, ki 20.7, kd 97.5; XTOL_REACHED after 95 evaluations), a factor of 3.69. A factor
  // of 3 leaves room for another NLopt version's path and still fails if the tuning stalled.
  EXPECT_GT(initial / best, 3.0) << initial << " -> " << best;
  EXPECT_LE(r["evaluations"].get<long>(), 100);
  EXPECT_TRUE(std::filesystem::exists(out / "tuned_problem.json"));
  EXPECT_TRUE(std::filesystem::exists(out / "report.json"));
  EXPECT_TRUE(std::filesystem::exists(out / "pid.csv"));
  // The history's minimum is the reported best.
  double lowest = initial;
  for (const auto& e : r["history"]) lowest = std::min(lowest, e["cost"].get<double>());
  EXPECT_EQ(lowest, best);
}

TEST(Tune, OneGainOptimumSurvivesIndependentProbes) {
  // Only kd, kp and ki held at the paper's values: a one-dimensional problem we can scan.
  const std::vector<std::string> set = {
      R"(tuning.pid.parameters=[{"key":"kd","lower":1,"upper":200,"log":true}])", "tuning.pid.algorithm=LN_SBPLX",
      "tuning.pid.xtol_rel=1e-6", "simulation.t_final=5"};
  const app::TuneArgs args{kTunePidProblem, "pid", 60, std::nullopt, set, Scratch("one_gain"), std::nullopt, true};
  const Json r = app::Tune(args);
  const double best = r["best"]["cost"], kd = r["best"]["values"][0];
  EXPECT_LT(best, r["initial"]["cost"].get<double>());

  const tune::TuningProblem t = tune::TuningProblem::Load({args.problem, args.controller, args.budget, args.seed, args.overrides});
  Rng rng(11);  // fixed seed: the probes are the same on every run
  for (int i = 0; i < 6; ++i) {
    const double probe = std::exp(rng.Uniform(0, std::log(200.0)));
    EXPECT_LE(best, t.Evaluate({probe}).cost) << "kd = " << probe;
  }
  // A fine scan of ±5% around the optimum finds nothing better by more than 1e-6 relative (the
  // step tolerance 1e-6 bounds how far from the true minimum SBPLX may stop; near a smooth
  // minimum that costs O(1e-12) relative, so 1e-6 is generous and still catches a wrong answer).
  for (int i = -10; i <= 10; ++i) {
    const double probe = kd * std::exp(0.005 * i);
    if (probe < 1 || probe > 200) continue;
    EXPECT_GE(t.Evaluate({probe}).cost, best * (1 - 1e-6)) << "kd = " << probe;
  }
  EXPECT_GT(kd, 1.01);   // an interior optimum: the problem is a real trade-off, not a bound
  EXPECT_LT(kd, 199.0);
}

TEST(Tune, SameSeedSameBytesAndOtherSeedOtherHistory) {
  const std::vector<std::string> set = {"tuning.pid.algorithm=GN_CRS2_LM", "simulation.t_final=4"};
  const auto a = Scratch("seed_a"), b = Scratch("seed_b"), c = Scratch("seed_c");
  app::Tune({kTunePidProblem, "pid", 40, 5, set, a, std::nullopt, true});
  app::Tune({kTunePidProblem, "pid", 40, 5, set, b, std::nullopt, true});
  const Json rc = app::Tune({kTunePidProblem, "pid", 40, 6, set, c, std::nullopt, true});
  // Wall times live under "timing" and nowhere else: without them the files are the same bytes.
  const auto without_timing = [](const std::string& text) {
    Json j = Json::parse(text);
    EXPECT_TRUE(j.contains("timing"));
    j.erase("timing");
    return j.dump();
  };
  const std::string ta = Read(a / "tune.json");
  EXPECT_FALSE(ta.empty());
  EXPECT_EQ(without_timing(ta), without_timing(Read(b / "tune.json")));
  EXPECT_EQ(Read(a / "report.json"), Read(b / "report.json"));
  const Json ra = Json::parse(ta);
  EXPECT_EQ(ra["seed"], 5);
  EXPECT_EQ(rc["seed"], 6);
  EXPECT_NE(ra["history"], rc["history"]);
}

TEST(Tune, OneAndTwoThreadsGiveTheSameBestAndHistory) {
  // Scenarios run in parallel within an evaluation and multistart's searches run in parallel:
  // both must leave no trace of the thread count in the results.
  const std::vector<std::string> set = {
      "simulation.t_final=2", "plant.torque_limit=60", "tuning.pid.algorithm=LN_COBYLA", "tuning.pid.starts=3",
      R"(tuning.pid.constraints=[{"metric":"saturation_time","max":0.05}])", R"(tuning.pid.aggregate="max")",
      R"(scenarios={"sample":{"count":4,"seed":5,"ranges":{"plant.m2":[0.8,1.6],"initial_state.q":[[1.2,0.5],[1.9,1.0]]}}})"};
  const Json one = app::Tune({kTunePidProblem, "pid", 24, 3, set, Scratch("threads_1"), 1, true});
  const Json two = app::Tune({kTunePidProblem, "pid", 24, 3, set, Scratch("threads_2"), 2, true});
  EXPECT_EQ(one["timing"]["threads"], 1);
  EXPECT_EQ(two["timing"]["threads"], 2);
  EXPECT_EQ(one["best"], two["best"]);
  EXPECT_EQ(one["history"], two["history"]);
  EXPECT_EQ(one["constraints"], two["constraints"]);
  std::set<int> starts;
  for (const auto& e : one["history"]) starts.insert(e["start"].get<int>());
  EXPECT_EQ(starts.size(), 3u);  // the three searches all ran
}

TEST(Tune, DivergingPointsArePenalisedNotFatal) {
  // FOSMC at 1 ms diverges for the paper's gains; the tuner must still run and report.
  const std::vector<std::string> set = {
      "tuning.fosmc.set=[\"simulation.control_period=1e-3\",\"simulation.t_final=2\"]"};
  const Json r = app::Tune({kTunePidProblem, "fosmc", 8, std::nullopt, set, Scratch("diverge"), std::nullopt, true});
  EXPECT_EQ(r["initial"]["scenarios"][0]["status"], "diverged");
  EXPECT_GE(r["initial"]["cost"].get<double>(), 1e6);  // the penalty, at least once
  EXPECT_EQ(r["evaluations"], 8);
}

}  // namespace
}  // namespace koopctl
