// `koopctl tune` as a user runs it: outputs, reproduction by `simulate`, and bad input (exit 2,
// one line naming file and key, nothing written).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>

#include "../app/cli_helpers.hpp"

namespace koopctl::testing {
namespace {

const std::string kProblem = SourcePath("problems/tune_pid.json");

TEST(TuneCli, TunedProblemReproducesTheTunedRun) {
  const auto dir = ScratchDir("tune_cli_ok");
  // A model-space KFOSMC rides along to check that its relative model path is re-based.
  const CliResult ok = RunCli("tune " + kProblem + " --controller pid --budget 15 --set simulation.t_final=4 --set " +
                              "'controllers.kms={\"type\":\"kfosmc\",\"mode\":\"model_space\",\"model\":\"models/paper_K.json\"}'" +
                              " --out " + (dir / "tune").string());
  ASSERT_EQ(ok.status, 0) << ok.err;
  const auto tune = nlohmann::json::parse(ReadText(dir / "tune" / "tune.json"));
  EXPECT_EQ(tune["evaluations"], 15);
  const auto tuned = nlohmann::json::parse(ReadText(dir / "tune" / "tuned_problem.json"));
  EXPECT_EQ(tuned["controllers"]["pid"]["kp"], tune["best"]["values"][0]);
  EXPECT_NE(tuned["controllers"]["kms"]["model"], "models/paper_K.json");  // re-based to the output folder

  const CliResult sim = RunCli("simulate " + (dir / "tune" / "tuned_problem.json").string() +
                               " --controllers pid,kms --out " + (dir / "sim").string());
  ASSERT_EQ(sim.status, 0) << sim.err;
  const auto a = nlohmann::json::parse(ReadText(dir / "tune" / "report.json"));
  const auto b = nlohmann::json::parse(ReadText(dir / "sim" / "report.json"));
  EXPECT_EQ(a["runs"][0]["metrics"], b["runs"][0]["metrics"]);  // bit-identical: same deterministic run
  const auto& m = b["runs"][0]["metrics"];
  const double j = m["ise"][0].get<double>() + m["ise"][1].get<double>() +
                   1e-4 * (m["effort"][0].get<double>() + m["effort"][1].get<double>());
  EXPECT_NEAR(j, tune["best"]["cost"].get<double>(), 1e-12 * j);  // association of the sum only
}

struct BadCase {
  std::string args, expected;
};

TEST(TuneCli, BadInputExitsTwoAndWritesNothing) {
  const std::vector<BadCase> cases = {
      {"--controller pdi", "--controller: no controller \"pdi\""},
      {"--controller pid --set tuning.pid.parameters[0]=x", "tuning.pid.parameters[0]: unknown key"},
      {"--controller pid --set 'tuning.pid.parameters=[{\"key\":\"kpp\",\"lower\":1,\"upper\":2}]'",
       "tuning.pid.parameters[0].key: controllers.pid has no key \"kpp\" (did you mean \"kp\"?)"},
      {"--controller pid --set 'tuning.pid.parameters=[{\"key\":\"kp\",\"lower\":3,\"upper\":2}]'",
       "tuning.pid.parameters[0].lower: expected lower < upper"},
      {"--controller pid --set tuning.pid.algorithm=LN_BOBYQ",
       "tuning.pid.algorithm: unsupported algorithm \"LN_BOBYQ\" (did you mean \"LN_BOBYQA\"?)"},
      {"--controller fosmc --set 'tuning.fosmc.parameters=[{\"key\":\"mu\",\"lower\":0.5,\"upper\":1.5}]'",
       "tuning.fosmc.parameters[0]: mu = 1.5 is rejected"},
      {"--controller pid --set cost.tracking=ise2", "cost.tracking"},
      {"--controller pid --set 'scenarios=[{\"name\":\"a\",\"wieght\":1}]'", "scenarios[0].wieght: unknown key"},
      {"--controller pid --set tuning.pid=null", "tuning"},
      {"--controller pid --budget 0", "--budget"},
  };
  for (const auto& c : cases) {
    const auto dir = ScratchDir("tune_cli_bad");
    const CliResult r = RunCli("tune " + kProblem + " " + c.args + " --out " + (dir / "out").string());
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out")) << c.args;
  }
}

}  // namespace
}  // namespace koopctl::testing
