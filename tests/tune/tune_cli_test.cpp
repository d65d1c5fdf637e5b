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
  // One kp for both joints, written back through the declaration as [kp, kp] with every other key.
  const nlohmann::json kp = tune["best"]["values"][0];
  EXPECT_EQ(tuned["controllers"]["pid"]["kp"], nlohmann::json::array({kp, kp}));
  for (const char* key : {"type", "ki", "kd", "output"}) EXPECT_TRUE(tuned["controllers"]["pid"].contains(key)) << key;
  // Optionals that are none are left out, not written as null (absent and null read alike).
  for (const char* key : {"integral_limit", "model"}) EXPECT_FALSE(tuned["controllers"]["pid"].contains(key)) << key;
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

double Sum(const nlohmann::json& pair) { return pair[0].get<double>() + pair[1].get<double>(); }

TEST(TuneCli, AModelSpaceKfosmcTunesLikeAnyController) {
  // The linear model it drives is a plant kind of sim::Simulate, the one loop: tune has no case
  // of its own for it, and its runs say that they act on the model.
  const auto dir = ScratchDir("tune_cli_model_space");
  const CliResult ok = RunCli("tune " + kProblem + " --controller kms --budget 6 --set simulation.t_final=2 --set " +
                              "'controllers.kms={\"type\":\"kfosmc\",\"mode\":\"model_space\",\"kr\":10,\"model\":\"models/paper_K.json\"}'" +
                              " --set 'tuning.kms={\"algorithm\":\"LN_BOBYQA\",\"parameters\":[{\"key\":\"kr\",\"lower\":1,\"upper\":50}]}'" +
                              " --out " + dir.string());
  ASSERT_EQ(ok.status, 0) << ok.err;
  const auto tune = nlohmann::json::parse(ReadText(dir / "tune.json"));
  EXPECT_LE(tune["best"]["cost"].get<double>(), tune["initial"]["cost"].get<double>());
  const auto report = nlohmann::json::parse(ReadText(dir / "report.json"));
  EXPECT_EQ(report["runs"][0]["acts_on"], "model");
  EXPECT_EQ(report["runs"][0]["status"], "ok");
}

TEST(TuneCli, SimulateOfTheTunedProblemReproducesEveryScenarioCost) {
  // Listed and sampled scenarios (payload, friction, initial state), a torque limit, a constraint.
  const auto dir = ScratchDir("tune_cli_scenarios");
  const std::string scenarios =
      R"('scenarios={"list":[{"name":"nominal"},{"name":"heavy","weight":0.5,"set":["plant.m2=1.5"]}],)"
      R"("sample":{"count":3,"seed":9,"ranges":{"plant.m2":[0.8,1.6],"initial_state.q":[[1.2,0.5],[1.9,1.0]]}}}')";
  const CliResult ok = RunCli("tune " + kProblem + " --controller pid --budget 12 --set simulation.t_final=3" +
                              " --set plant.torque_limit=60 --set tuning.pid.algorithm=LN_COBYLA --set " +
                              R"('tuning.pid.constraints=[{"metric":"saturation_time","max":0.05}]')" + " --set " +
                              scenarios + " --out " + (dir / "tune").string());
  ASSERT_EQ(ok.status, 0) << ok.err;
  const auto tune = nlohmann::json::parse(ReadText(dir / "tune" / "tune.json"));
  ASSERT_EQ(tune["scenarios"].size(), 5u);
  EXPECT_EQ(tune["scenario_sample"]["seed"], 9);
  for (size_t s = 0; s < tune["scenarios"].size(); ++s) {
    std::string sets;
    for (const auto& o : tune["scenarios"][s]["set"]) sets += " --set '" + o.get<std::string>() + "'";
    const auto out = dir / ("sim" + std::to_string(s));
    const CliResult sim = RunCli("simulate " + (dir / "tune" / "tuned_problem.json").string() + " --controllers pid" +
                                 sets + " --out " + out.string());
    ASSERT_EQ(sim.status, 0) << sim.err;
    const auto report = nlohmann::json::parse(ReadText(out / "report.json"));
    const auto& m = report["runs"][0]["metrics"];
    // J = ISE + 1e-4 ∫τ² (the problem's cost block), from simulate's own metrics.
    const double j = Sum(m["ise"]) + 1e-4 * Sum(m["effort"]);
    const double reported = tune["best"]["scenarios"][s]["cost"];
    EXPECT_NEAR(j, reported, 1e-9 * reported) << tune["scenarios"][s]["name"];
    EXPECT_EQ(m["saturation_time"][0].get<double>(), tune["best"]["scenarios"][s]["saturation_time"][0].get<double>());
  }
}

TEST(TuneCli, ProgressLineOnATerminalOnly) {
  const auto dir = ScratchDir("tune_cli_progress");
  const std::string args = "tune " + kProblem + " --controller pid --budget 3 --set simulation.t_final=1 --out ";
  // stderr to a file is not a terminal: nothing but the summary on stdout.
  const CliResult plain = RunCli(args + (dir / "a").string());
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_EQ(plain.err, "");
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "util-linux script(1) not found";
  // script(1) runs the command on a pseudo-terminal and copies what it shows to a file.
  const auto run_on_tty = [&](const std::string& extra, const std::string& out) {
    const auto log = dir / (out + ".log");
    const std::string command = "script -qec '" + std::string(KOOPCTL_BINARY) + " " + args + (dir / out).string() +
                                extra + "' " + log.string() + " >/dev/null 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
    return ReadText(log);
  };
  const std::string shown = run_on_tty("", "b");
  EXPECT_NE(shown.find("\rtune: evaluation 3/3"), std::string::npos) << shown;
  EXPECT_NE(shown.find("(feasible)"), std::string::npos) << shown;
  EXPECT_NE(shown.find("ETA"), std::string::npos) << shown;
  EXPECT_EQ(run_on_tty(" --quiet", "c").find("tune: evaluation"), std::string::npos);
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
      {"--controller pid --threads 0", "--threads"},
      {"--controller pid --set tuning.pid.algorithm=LN_COBYLA --set "
       "'tuning.pid.constraints=[{\"metric\":\"saturation_tme\",\"max\":0}]'",
       "tuning.pid.constraints[0].metric: expected one of \"max_abs_commanded_torque\", \"max_abs_torque\", "
       "\"saturation_time\", \"max_abs_error\", \"max_abs_error_after\", \"diverged\", got \"saturation_tme\" "
       "(did you mean \"saturation_time\"?)"},
      {"--controller pid --set 'tuning.pid.aggregate={\"cvar\":1.5}'",
       "tuning.pid.aggregate.cvar: expected alpha in (0, 1)"},
      {"--controller pid --set 'scenarios={\"sample\":{\"count\":3,\"seed\":1,\"ranges\":{\"plant.m2\":[1.6,0.8]}}}'",
       "scenarios.sample.ranges.plant.m2: inverted range, lo = 1.6 > hi = 0.8"},
      {"--controller pid --set 'tuning.pid.algorithm=[\"GN_DIRECT_L\",\"LN_BOBYQAA\"]'",
       "tuning.pid.algorithm[1]: unsupported algorithm \"LN_BOBYQAA\" (did you mean \"LN_BOBYQA\"?)"},
      {"--controller pid --set 'tuning.pid.constraints=[{\"metric\":\"saturation_time\",\"max\":0}]'",
       "tuning.pid.algorithm: LN_BOBYQA cannot take the 1 constraint(s) of"},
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
