// tune::TuningProblem, the evaluator: it builds once and sets gains on built controllers, so it
// must agree with the plain simulate path; it runs scenarios in parallel, so its results must not
// depend on the thread count; it identifies an inline KFOSMC model once.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "koopctl/app/commands.hpp"
#include "koopctl/app/tune.hpp"
#include "koopctl/control/factory.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/io/problem.hpp"
#include "koopctl/tune/evaluator.hpp"
#include "tune_pid_problem.hpp"

namespace koopctl {
namespace {

using testing::kTunePidProblem;

// Short runs under a torque limit, with sampled payload and initial states.
const std::vector<std::string> kRobust = {
    "simulation.t_final=2", "plant.torque_limit=30",
    R"(scenarios={"list":[{"name":"nominal"}],"sample":{"count":5,"seed":2,"ranges":{"plant.m2":[0.8,1.6],"initial_state.q":[[1.2,0.5],[1.9,1.0]]}}})",
    R"(tuning.pid.constraints=[{"metric":"saturation_time","max":0.05},{"metric":"max_abs_commanded_torque","joint":0,"max":80},{"metric":"max_abs_error_after","t":1,"max":0.5}])",
    "tuning.pid.algorithm=LN_COBYLA", R"(tuning.pid.aggregate={"cvar":0.5})"};

TEST(Evaluator, AgreesWithThePlainSimulatePathScenarioByScenario) {
  const tune::TuningProblem t = tune::TuningProblem::Load({kTunePidProblem, "pid", std::nullopt, std::nullopt, kRobust});
  ASSERT_EQ(t.scenarios().size(), 6u);
  const std::vector<double> gains{120, 15, 35};
  const tune::TuningProblem::Evaluation e = t.Evaluate(gains);
  // saturation_time per joint (2), commanded torque of joint 0 (1), error after 1 s per joint (2).
  ASSERT_EQ(t.options().constraints.size(), 5u);
  double worst_saturation = 0;
  for (size_t s = 0; s < t.scenarios().size(); ++s) {
    std::vector<std::string> overrides = kRobust;
    for (const auto& o : t.scenarios()[s].set) overrides.push_back(o);
    overrides.insert(overrides.end(), {"controllers.pid.kp=[120,120]", "controllers.pid.ki=[15,15]", "controllers.pid.kd=[35,35]"});
    io::Problem p = io::LoadProblem(kTunePidProblem, overrides, {.only = {"pid"}, .build_model = nullptr});
    const Json run = app::RunController(p, p.controllers.front()).summary;
    const Json& m = run["metrics"];
    // The same run through another path: equal to the last bit.
    EXPECT_EQ(e.metrics[s].ToJson()["ise"], m["ise"]) << s;
    EXPECT_EQ(e.values[s][0], m["saturation_time"][0].get<double>()) << s;
    EXPECT_EQ(e.values[s][1], m["saturation_time"][1].get<double>()) << s;
    EXPECT_EQ(e.values[s][2], m["max_abs_commanded_torque"][0].get<double>()) << s;
    worst_saturation = std::max(worst_saturation, m["saturation_time"][0].get<double>());
    EXPECT_LE(m["max_abs_torque"][0].get<double>(), 30.0);  // the plant clips at the limit
  }
  EXPECT_GT(worst_saturation, 0);  // the limit binds, so the constraint values were exercised
  EXPECT_EQ(e.g[0], worst_saturation - 0.05);  // g = worst scenario - max
}

TEST(Evaluator, TunedBlockIsWrittenThroughItsDeclaration) {
  const tune::TuningProblem t = tune::TuningProblem::Load({kTunePidProblem, "pid", std::nullopt, std::nullopt, {}});
  const Json tuned = t.WithValues({120, 15, 35});
  const Json& block = tuned["controllers"]["pid"];
  EXPECT_EQ(block["kp"], Json::array({120.0, 120.0}));
  EXPECT_EQ(block["kd"], Json::array({35.0, 35.0}));
  // Every declared key with a default is there, the defaults the file left out included (output);
  // the optionals that are none (integral_limit, model) are left out, as absent reads as none.
  const Json declared = schema::ObjectSchema<control::PidSpec>()["properties"];
  for (const auto& key : declared.items())
    EXPECT_EQ(block.contains(key.key()), key.value().contains("default")) << key.key();
  EXPECT_TRUE(block.contains("output"));
  EXPECT_FALSE(block.contains("integral_limit"));
  // Reading the written block and writing it again changes nothing: the writer and reader agree.
  ConfigNode node(block, "tuned", "controllers.pid");
  EXPECT_EQ(schema::WriteValue(control::ReadController(node)), block);
  // The other blocks are as the problem file has them.
  EXPECT_EQ(tuned["plant"], ReadJsonFile(kTunePidProblem)["plant"]);
}

TEST(Evaluator, SameBitsForEveryThreadCount) {
  const tune::TuningProblem t = tune::TuningProblem::Load({kTunePidProblem, "pid", std::nullopt, std::nullopt, kRobust});
  const auto evaluate = [&](size_t threads) {
    const tbb::global_control pool(tbb::global_control::max_allowed_parallelism, threads);
    return t.Evaluate({90, 8, 30});
  };
  const auto one = evaluate(1), two = evaluate(2);
  EXPECT_EQ(one.cost, two.cost);
  EXPECT_EQ(one.g, two.g);
  for (size_t s = 0; s < one.scenarios.size(); ++s) EXPECT_EQ(one.scenarios[s].cost, two.scenarios[s].cost);
}

TEST(Evaluator, ParametersMustBeGainsAndBoundsAccepted) {
  const auto message = [](const std::vector<std::string>& set, const std::string& controller) {
    try {
      tune::TuningProblem::Load({kTunePidProblem, controller, std::nullopt, std::nullopt, set});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message({R"(tuning.pid.parameters=[{"key":"output","lower":1,"upper":2,"initial":1}])"}, "pid")
                .find("tuning.pid.parameters[0].key: \"output\" is not a gain of the pid controller that a tuner can "
                      "set (gains: kp, ki, kd)"),
            std::string::npos);
  EXPECT_NE(message({R"(tuning.fosmc.parameters=[{"key":"mu","lower":0.5,"upper":1.5}])"}, "fosmc")
                .find("tuning.fosmc.parameters[0]: mu = 1.5 is rejected"),
            std::string::npos);
}

TEST(Evaluator, InlineKfosmcRecipeIsIdentifiedOnce) {
  // A small recipe (4 episodes of 0.4 s) on the tune problem's arm: cheap, and enough to drive it.
  const std::string recipe = R"(controllers.kf={"type":"kfosmc","alpha":10,"beta":5,"mu":0.75,"kr":10,"model":{)"
                             R"("collect":{"episodes":4,"samples":200,"sample_time":0.002,"seed":7,)"
                             R"("initial_state":{"q_min":[-1.5,-1.5],"q_max":[2.0,1.5],"dq_min":[-1.5,-1.5],"dq_max":[1.5,1.5]},)"
                             R"("set_point":{"q_min":[-1.5,-1.5],"q_max":[2.0,1.5]},)"
                             R"("stabilizer":{"kp":[60,30],"kd":[15,8],"gravity_compensation":true},)"
                             R"("excitation":{"type":"multisine","amplitude":[15,6],"bandwidth":30,"components":24}},)"
                             R"("identify":{"method":"edmdc","state":["q1","q2","dq1","dq2"],"input":["tau1","tau2"],)"
                             R"("dictionary":[{"type":"identity"},{"type":"trig","of":["q1","q2"],"sums":"pairs"}],)"
                             R"("regularization":{"type":"ridge","lambda":1e-8},"solver":"closed_form"}}})";
  const std::vector<std::string> set = {
      recipe, "simulation.t_final=1", "simulation.control_period=2e-4",
      R"(tuning.kf={"algorithm":"LN_BOBYQA","budget":4,"parameters":[{"key":"kr","lower":1,"upper":50,"log":true}]})",
      R"(scenarios=[{"name":"a"},{"name":"b","set":["plant.m2=1.3"]}])"};
  const auto dir = std::filesystem::temp_directory_path() / "koopctl_evaluator_kfosmc";
  std::filesystem::remove_all(dir);
  const Json r = app::Tune({kTunePidProblem, "kf", std::nullopt, std::nullopt, set, dir, 1, true});
  EXPECT_EQ(r["identifications"], 1);  // two scenarios, five evaluations, one identification
  EXPECT_EQ(r["evaluations"], 4);
  EXPECT_TRUE(std::filesystem::exists(dir / "kf_model.json"));
  const Json tuned = ReadJsonFile(dir / "tuned_problem.json");
  EXPECT_EQ(tuned["controllers"]["kf"]["model"], "kf_model.json");
  // The tuned problem runs from the saved model and repeats the tuned nominal run exactly.
  io::Problem p = io::LoadProblem(dir / "tuned_problem.json", {}, {.only = {"kf"}, .build_model = nullptr});
  const Json run = app::RunController(p, p.controllers.front()).summary;
  EXPECT_EQ(run["metrics"], ReadJsonFile(dir / "report.json")["runs"][0]["metrics"]);
}

}  // namespace
}  // namespace koopctl
