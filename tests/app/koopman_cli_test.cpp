// End-to-end checks of collect → identify → validate and of KFOSMC on the arm.

#include <gtest/gtest.h>

#include <fstream>

#include "cli_helpers.hpp"
#include "koopctl/core/config.hpp"
#include "koopctl/core/csv.hpp"

namespace koopctl {
namespace {

using testing::ReadText;
using testing::RunCli;
using testing::ScratchDir;
using testing::SourcePath;

void WriteFile(const std::filesystem::path& path, const std::string& text) { std::ofstream(path) << text; }

TEST(CliKoopmanTest, RecommendedConfigBeatsPlainDmdOnHeldOutEpisodes) {
  const auto dir = ScratchDir("koopman_flow");
  WriteFile(dir / "dmd.json", R"({"method": "dmd", "state": ["q1","q2","dq1","dq2"], "input": ["tau1","tau2"]})");
  // The shipped collect problem, shortened: 30 episodes of 800 samples.
  const std::string collect = "collect " + SourcePath("problems/arm_collect.json") +
                              " --set collect.episodes=30 --set collect.samples=800";
  ASSERT_EQ(RunCli(collect + " --out " + (dir / "train.csv").string()).status, 0);
  // Held-out episodes: another seed.
  const auto r = RunCli(collect + " --set collect.seed=2 --set collect.episodes=10 --out " + (dir / "test.csv").string());
  ASSERT_EQ(r.status, 0) << r.err;
  // Same problem and seed, same bytes.
  ASSERT_EQ(RunCli(collect + " --out " + (dir / "again.csv").string()).status, 0);
  EXPECT_EQ(ReadText(dir / "train.csv"), ReadText(dir / "again.csv"));
  EXPECT_EQ(Json::parse(ReadText(dir / "train.csv.json"))["seed"], 1);  // provenance in the sidecar
  const CsvTable train = ReadCsv(dir / "train.csv");
  EXPECT_EQ(train.rows(), 30 * 800);
  EXPECT_TRUE(train.HasColumn("episode"));

  for (const auto& [name, config] : {std::pair<std::string, std::string>{"dmd", (dir / "dmd.json").string()},
                                     {"rec", SourcePath("problems/arm_identify.json")}}) {
    const auto model = (dir / (name + "_model.json")).string();
    const auto fit = RunCli("identify " + (dir / "train.csv").string() + " --config " + config + " --out " + model);
    ASSERT_EQ(fit.status, 0) << fit.err;
    const auto val = RunCli("validate " + model + " " + (dir / "test.csv").string() + " --horizon 1 --out " +
                            (dir / (name + "_val.json")).string());
    ASSERT_EQ(val.status, 0) << val.err;
  }
  const Json dmd = Json::parse(ReadText(dir / "dmd_val.json"));
  const Json rec = Json::parse(ReadText(dir / "rec_val.json"));
  ASSERT_EQ(dmd["names"][2], "dq1");
  for (int i : {2, 3}) {
    const double ratio = dmd["nrmse"][i].get<double>() / rec["nrmse"][i].get<double>();
    std::cout << "one-step nrmse of " << dmd["names"][i].get<std::string>() << ": dmd "
              << dmd["nrmse"][i] << ", recommended " << rec["nrmse"][i] << " (" << ratio << "x)\n";
    EXPECT_GE(ratio, 4.0);  // the issue's bar; measured about 11x
  }
  // The saved model is the contract's.
  const Json model = Json::parse(ReadText(dir / "rec_model.json"));
  for (const char* key : {"method", "dt", "state_names", "input_names", "dictionary", "A", "B", "C", "eigenvalues", "fit"}) {
    EXPECT_TRUE(model.contains(key)) << key;
  }
}

TEST(CliKoopmanTest, KfosmcOnTheMismatchedArmTracksAtLeastAsWellAsFosmc) {
  const auto dir = ScratchDir("payload");
  const auto r = RunCli("simulate " + SourcePath("problems/payload_mismatch.json") + " --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const Json report = Json::parse(ReadText(dir / "report.json"));
  const Json& fosmc = report["runs"][0];
  const Json& kfosmc = report["runs"][1];
  ASSERT_EQ(kfosmc["name"], "kfosmc");
  EXPECT_EQ(kfosmc["acts_on"], "arm");
  EXPECT_EQ(kfosmc["status"], "ok");
  EXPECT_TRUE(std::filesystem::exists(dir / "kfosmc_model.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "kfosmc_data.csv"));
  for (int i = 0; i < 2; ++i) {
    const double f = fosmc["metrics"]["rmse"][i], k = kfosmc["metrics"]["rmse"][i];
    std::cout << "joint " << i + 1 << " rmse: fosmc " << f << ", kfosmc " << k << "\n";
    EXPECT_LE(k, 0.5 * f);  // the issue's target; measured 3.4x and 8.3x lower
  }
}

TEST(CliKoopmanTest, ModelSpaceVariantIsLabelledAndTracksItsOwnModel) {
  const auto dir = ScratchDir("model_space");
  const auto r = RunCli("simulate " + SourcePath("problems/paper_2dof.json") +
                        " --controllers kfosmc_model_space --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const Json run = Json::parse(ReadText(dir / "report.json"))["runs"][0];
  EXPECT_EQ(run["acts_on"], "model");
  EXPECT_NE(run["note"].get<std::string>().find("not the arm"), std::string::npos);
  EXPECT_EQ(run["status"], "ok");
  // With the corrected law the model slides (s = e + α D^μ e + β D^-μ e → 0 as exp(-K_r t)), and
  // on the surface e decays only as slowly as the fractional dynamics allow: |e1(4 s)| is tenths.
  EXPECT_LT(std::max(run["metrics"]["max_abs_surface"][0].get<double>(),
                     run["metrics"]["max_abs_surface"][1].get<double>()), 1e-3);
  EXPECT_GT(std::abs(run["metrics"]["error_at"]["4"][0].get<double>()), 0.1);
  // The paper's figure (e(4 s) ≈ 0) needs the shortcut law, which does not slide: its dropped
  // initial-value terms act as extra gain on the error.
  const auto shortcut = ScratchDir("model_space_shortcut");
  ASSERT_EQ(RunCli("simulate " + SourcePath("problems/paper_2dof.json") +
                   " --controllers kfosmc_model_space --set controllers.kfosmc_model_space.variant=shortcut --out " +
                   shortcut.string()).status, 0);
  const Json old = Json::parse(ReadText(shortcut / "report.json"))["runs"][0];
  EXPECT_LT(std::abs(old["metrics"]["error_at"]["4"][0].get<double>()), 0.01);
}

using testing::BadCase;

class CliBadDataTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(CliBadDataTest, IdentifyExitsTwoNamingTheRowAndWritesNothing) {
  const auto dir = ScratchDir("bad_data_" + GetParam().name);
  WriteFile(dir / "data.csv", GetParam().input);
  WriteFile(dir / "config.json", R"({"method": "edmdc", "dictionary": [{"type": "identity"}, {"type": "monomials", "degree": 2}]})");
  const auto out = dir / "model.json";
  testing::ExpectBadInput(RunCli("identify " + (dir / "data.csv").string() + " --config " +
                                 (dir / "config.json").string() + " --out " + out.string()),
                          GetParam().expected, out);
}

const std::string kHeader = "t,q1,q2,dq1,dq2,tau1,tau2\n";
INSTANTIATE_TEST_SUITE_P(
    Cases, CliBadDataTest,
    ::testing::Values(
        BadCase{"nan", kHeader + "0,0,0,0,0,0,0\n0.1,nan,0,0,0,0,0\n", "line 3, column q1: expected a finite number"},
        BadCase{"text", kHeader + "0,0,0,0,0,0,0\n0.1,0,0,x,0,0,0\n", "line 3, column dq1: expected a finite number, got \"x\""},
        BadCase{"ragged", kHeader + "0,0,0,0,0,0,0\n0.1,0,0,0,0,0\n", "line 3: expected 7 cells"},
        BadCase{"backwards", kHeader + "0,0,0,0,0,0,0\n0.1,0,0,0,0,0,0\n0.05,0,0,0,0,0,0\n", "line 4, column t: time 0.05 does not increase"},
        // Printed to 0.01 s (0.35): 0.1 is 0.05 s off the grid 0.15 k - 0.025 that fits best.
        BadCase{"nonuniform", kHeader + "0,0,0,0,0,0,0\n0.1,0,0,0,0,0,0\n0.35,0,0,0,0,0,0\n", "line 3, column t: time 0.1 s is off the uniform grid t0 + k dt"},
        BadCase{"missing_column", "t,q1,q2,dq1,tau1,tau2\n0,0,0,0,0,0\n", "missing column \"dq2\""},
        BadCase{"duplicate_column", "t,q1,q1,q2,dq1,dq2,tau1,tau2\n", "duplicate column \"q1\""},
        BadCase{"too_few", kHeader + "0,0,0,0,0,0,0\n0.1,1,0,0,0,0,0\n0.2,0,1,0,0,0,0\n", "snapshot"}),
    [](const auto& param_info) { return param_info.param.name; });

TEST(CliKoopmanTest, DictionaryThatWouldExhaustMemoryIsRefused) {
  const auto dir = ScratchDir("huge_dictionary");
  std::string csv = kHeader;
  for (int k = 0; k < 50; ++k) csv += std::to_string(0.01 * k) + ",0.1,0.2,0.3,0.4,0.5,0.6\n";
  WriteFile(dir / "data.csv", csv);
  WriteFile(dir / "config.json", R"({"method": "edmd", "dictionary": [{"type": "monomials", "degree": 400}]})");
  testing::ExpectBadInput(RunCli("identify " + (dir / "data.csv").string() + " --config " +
                                 (dir / "config.json").string() + " --out " + (dir / "model.json").string()),
                          "degree", dir / "model.json");
}

}  // namespace
}  // namespace koopctl
