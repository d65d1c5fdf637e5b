// Bugs of issue 9, end to end: each used to give a silent wrong answer, a crash or a raw library
// message; each now exits 2 with one line naming the file and the key or position (or, for the
// recipe, uses the problem's integrator).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"

namespace koopctl {
namespace {
namespace fs = std::filesystem;

using testing::ExpectBadInput;
using testing::ReadText;
using testing::RunCli;
using testing::ScratchDir;
using testing::SourcePath;

using testing::kPaper;

using testing::Write;

const char* kSmallProblem = R"({"plant": {"type": "two_link_arm", "m1": %M1%}, "initial_state": {"q": [0, 0]},
  "reference": {"type": "constant", "value": [0, 0]},
  "simulation": {"t_final": 1, "control_period": 1e-3}, "controllers": {"free": {"type": "none"}}})";

std::string SmallProblem(const std::string& m1) {
  std::string text = kSmallProblem;
  text.replace(text.find("%M1%"), 4, m1);
  return text;
}

TEST(RobustCliTest, APeriodSoSmallTheStepCountOverflowsIsRefused) {
  // It used to run zero steps and report "ok" with an empty trajectory.
  const fs::path out = ScratchDir("tiny_period") / "out";
  ExpectBadInput(RunCli("simulate " + kPaper + " --controllers pid --set simulation.control_period=1e-300 --out " +
                        out.string()),
                 "paper_2dof.json: simulation.control_period", out);
}

TEST(RobustCliTest, DeeplyNestedJsonIsRefusedNotACrash) {
  // It used to crash simulate with a segmentation fault (exit 139).
  const fs::path dir = ScratchDir("deep_json");
  Write(dir / "deep.json", "{\"name\": " + std::string(100000, '[') + std::string(100000, ']') + "}");
  ExpectBadInput(RunCli("simulate " + (dir / "deep.json").string() + " --out " + (dir / "out").string()),
                 "deep.json: line 1, column", dir / "out");
  // The same through --set.
  ExpectBadInput(RunCli("simulate " + kPaper + " --set description=" + std::string(1000, '[') + " --out " +
                        (dir / "out").string()),
                 "--set description: line 1, column", dir / "out");
}

TEST(RobustCliTest, ANumberThatOverflowsIsReportedWithFileAndPosition) {
  // It used to exit 1 with nlohmann's raw text and no file name.
  const fs::path dir = ScratchDir("overflow");
  Write(dir / "p.json", SmallProblem("1e400"));
  ExpectBadInput(RunCli("simulate " + (dir / "p.json").string() + " --out " + (dir / "out").string()),
                 "p.json: line 1, column 42: number 1e400 overflows a double", dir / "out");
  ExpectBadInput(RunCli("simulate " + kPaper + " --set plant.m1=1e400 --out " + (dir / "out").string()),
                 "--set plant.m1: line 1, column 1: number 1e400 overflows", dir / "out");
}

class MemoryLimit : public ::testing::Test {
 protected:
  void SetUp() override { ::setenv("KOOPCTL_MEMORY_LIMIT", "1M", 1); }
  void TearDown() override { ::unsetenv("KOOPCTL_MEMORY_LIMIT"); }
};

TEST_F(MemoryLimit, SimulateStatesItsEstimateBeforeRunning) {
  // 2e5 rows of 11 numbers are about 50 MiB of CSV: over a 1 MiB budget.
  const fs::path out = ScratchDir("memory_simulate") / "out";
  const auto r = RunCli("simulate " + kPaper + " --controllers fosmc --set simulation.record_period=1e-4 --out " +
                        out.string());
  ExpectBadInput(r, "paper_2dof.json: simulation.record_period: 1 trajectories of 200001 rows would need about", out);
  EXPECT_NE(r.err.find("more than the memory budget of 1 MiB (KOOPCTL_MEMORY_LIMIT=1M)"), std::string::npos) << r.err;
}

TEST_F(MemoryLimit, CollectStatesItsEstimateBeforeRunning) {
  const fs::path out = ScratchDir("memory_collect") / "data.csv";
  ExpectBadInput(RunCli("collect " + SourcePath("problems/arm_collect.json") + " --out " + out.string()),
                 "arm_collect.json: collect: 40 episodes x 1000 samples would need about", out);
}

TEST(RobustCliTest, IdentifyStatesItsSnapshotEstimateBeforeFitting) {
  // The recommended lift has 153 regressors: its snapshot matrices over two collected episodes
  // exceed 1 MiB, which the config's own max_memory_gib (8 GiB) would let through.
  const fs::path dir = ScratchDir("memory_identify");
  const auto collected = RunCli("collect " + SourcePath("problems/arm_collect.json") +
                                " --set collect.episodes=2 --out " + (dir / "d.csv").string());
  ASSERT_EQ(collected.status, 0) << collected.err;
  ::setenv("KOOPCTL_MEMORY_LIMIT", "1M", 1);
  const fs::path out = dir / "model.json";
  const auto r = RunCli("identify " + (dir / "d.csv").string() + " --config " +
                        SourcePath("problems/arm_identify.json") + " --out " + out.string());
  ::unsetenv("KOOPCTL_MEMORY_LIMIT");
  // Streamed (issue 19): a wave of partial normal equations and a chunk of Θ per thread.
  ExpectBadInput(r, "arm_identify.json: dictionary: 153 regressors streamed in chunks of 1024 pairs", out);
  EXPECT_NE(r.err.find("more than the memory budget of 1 MiB (KOOPCTL_MEMORY_LIMIT=1M)"), std::string::npos) << r.err;
  // The COD of the stacked Θ holds all of it.
  nlohmann::json cod = nlohmann::json::parse(ReadText(SourcePath("problems/arm_identify.json")));
  cod["closed_form"] = {{"factorization", "cod"}};
  Write(dir / "cod.json", cod.dump());
  ::setenv("KOOPCTL_MEMORY_LIMIT", "1M", 1);
  const auto c = RunCli("identify " + (dir / "d.csv").string() + " --config " + (dir / "cod.json").string() +
                        " --out " + out.string());
  ::unsetenv("KOOPCTL_MEMORY_LIMIT");
  ExpectBadInput(c, "cod.json: dictionary: 153 regressors x 2000 samples (all of Θ, for factorization cod) would need "
                    "about", out);
}

TEST(RobustCliTest, AnInlineRecipeCollectsWithTheProblemsIntegrator) {
  // The recipe's data must be exactly what `koopctl collect` gives for the same plant, collect
  // block and simulation block; it used to be collected with default simulation options (RK4).
  const fs::path dir = ScratchDir("recipe_integrator");
  const std::string collect = R"({"episodes": 2, "samples": 60, "sample_time": 0.01, "seed": 3,
      "stabilizer": {"kp": [60, 30], "kd": [15, 8]},
      "excitation": {"type": "multisine", "amplitude": [5, 2], "bandwidth": 10, "components": 4}})";
  const std::string head = R"({"plant": {"type": "two_link_arm"}, "initial_state": {"q": [0, 0]},
    "reference": {"type": "constant", "value": [0, 0]},
    "simulation": {"t_final": 0.1, "control_period": 1e-3, "integrator": "%INTEGRATOR%", "rtol": 1e-3, "atol": 1e-3},)";
  const auto problem = [&](const std::string& integrator, const std::string& rest) {
    std::string text = head;
    text.replace(text.find("%INTEGRATOR%"), 12, integrator);
    return text + rest + "}";
  };
  Write(dir / "recipe.json",
        problem("dopri5", R"("controllers": {"k": {"type": "kfosmc", "mode": "arm", "model": {"collect": )" + collect +
                              R"(, "identify": {"method": "edmdc", "dictionary": [{"type": "identity"}]}}}})"));
  Write(dir / "dopri.json", problem("dopri5", R"("controllers": {"free": {"type": "none"}}, "collect": )" + collect));
  Write(dir / "rk4.json", problem("rk4", R"("controllers": {"free": {"type": "none"}}, "collect": )" + collect));
  ASSERT_EQ(RunCli("simulate " + (dir / "recipe.json").string() + " --out " + (dir / "sim").string()).status, 0);
  ASSERT_EQ(RunCli("collect " + (dir / "dopri.json").string() + " --out " + (dir / "dopri.csv").string()).status, 0);
  ASSERT_EQ(RunCli("collect " + (dir / "rk4.json").string() + " --out " + (dir / "rk4.csv").string()).status, 0);
  const std::string recipe_data = ReadText(dir / "sim" / "k_data.csv");
  EXPECT_EQ(recipe_data, ReadText(dir / "dopri.csv"));
  // The integrators really differ at these tolerances, so the comparison above can fail.
  EXPECT_NE(recipe_data, ReadText(dir / "rk4.csv"));
}

}  // namespace
}  // namespace koopctl
