// End-to-end checks of `koopctl simulate`: the report and trajectory contracts, reproducible
// bytes, divergence as a result, and bad input (exit 2, one stderr line, nothing written).

#include <gtest/gtest.h>

#include <algorithm>

#include "cli_helpers.hpp"
#include "koopctl/core/config.hpp"
#include "koopctl/core/csv.hpp"

namespace koopctl {
namespace {

using testing::ReadText;
using testing::RunCli;
using testing::ScratchDir;
using testing::SourcePath;

using testing::kPaper;

TEST(CliSimulateTest, WritesTheReportAndTrajectoryContracts) {
  const auto dir = ScratchDir("simulate");
  const auto r = RunCli("simulate " + kPaper + " --controllers pid,free --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const Json report = Json::parse(ReadText(dir / "report.json"));
  ASSERT_EQ(report["runs"].size(), 2u);
  const Json& pid = report["runs"][0];
  EXPECT_EQ(pid["name"], "pid");
  EXPECT_EQ(pid["status"], "ok");
  EXPECT_EQ(pid["trajectory"], "pid.csv");
  for (const char* key : {"iae", "ise", "itae", "rmse", "max_abs_error", "effort", "max_abs_torque",
                          "torque_variation"}) {
    EXPECT_EQ(pid["metrics"][key].size(), 2u) << key;
  }
  // docs/paper_notes.md: PID, torque output, Lagrangian Coriolis: e1(4 s) = 0.849, e2(4 s) = 0.205.
  EXPECT_NEAR(pid["metrics"]["error_at"]["4"][0].get<double>(), 0.849, 1e-3);
  EXPECT_NEAR(pid["metrics"]["error_at"]["4"][1].get<double>(), 0.205, 1e-3);
  const CsvTable csv = ReadCsv(dir / "pid.csv");
  EXPECT_EQ(csv.header, (std::vector<std::string>{"t", "q1", "q2", "dq1", "dq2", "tau1", "tau2",
                                                  "q1_ref", "q2_ref"}));
  EXPECT_EQ(csv.rows(), 2001);  // record_period 0.01 s over 20 s
}

TEST(CliSimulateTest, SameInputsGiveTheSameBytes) {
  const auto a = ScratchDir("bytes_a"), b = ScratchDir("bytes_b");
  const std::string args = "simulate " + kPaper + " --controllers pid --set simulation.t_final=2 --out ";
  ASSERT_EQ(RunCli(args + a.string()).status, 0);
  ASSERT_EQ(RunCli(args + b.string()).status, 0);
  EXPECT_EQ(ReadText(a / "report.json"), ReadText(b / "report.json"));
  EXPECT_EQ(ReadText(a / "pid.csv"), ReadText(b / "pid.csv"));
}

TEST(CliSimulateTest, FosmcAtOneMillisecondIsReportedAsDiverged) {
  const auto dir = ScratchDir("diverged");
  const auto r = RunCli("simulate " + kPaper +
                        " --controllers fosmc --set simulation.control_period=1e-3 --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = ReadText(dir / "report.json");
  const Json report = Json::parse(text);
  const Json& run = report["runs"][0];
  EXPECT_EQ(run["status"], "diverged");
  EXPECT_GT(run["t_end"].get<double>(), 0.0);
  EXPECT_LT(run["t_end"].get<double>(), 20.0);
  EXPECT_TRUE(run.contains("message"));
  // No NaN or infinity in the run (nlohmann writes them as null).
  const std::string runs = report["runs"].dump();
  EXPECT_EQ(runs.find("null"), std::string::npos);
  EXPECT_EQ(text.find("NaN"), std::string::npos);
}

TEST(CliSimulateTest, PrintsAndReportsThePlantsWarnings) {
  // The PUMA 560's published inertias of links 1 and 3 violate the triangle inequality: accepted,
  // said on stderr, and kept in the report. The paper's arm has none.
  const auto dir = ScratchDir("warnings");
  const auto r = RunCli("simulate " + SourcePath("problems/puma560.json") +
                        " --controllers pid --set simulation.t_final=0.01 --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2) << r.err;
  EXPECT_NE(r.err.find("koopctl: warning: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("link 'link3'"), std::string::npos) << r.err;
  const Json report = Json::parse(ReadText(dir / "report.json"));
  ASSERT_EQ(report["warnings"].size(), 2u);
  EXPECT_NE(report["warnings"][0].get<std::string>().find("triangle inequality"), std::string::npos);

  const auto paper = ScratchDir("no_warnings");
  const auto p = RunCli("simulate " + kPaper + " --controllers pid --set simulation.t_final=0.01 --out " + paper.string());
  ASSERT_EQ(p.status, 0) << p.err;
  EXPECT_TRUE(p.err.empty()) << p.err;
  EXPECT_FALSE(Json::parse(ReadText(paper / "report.json")).contains("warnings"));
}

using testing::BadCase;

class CliBadInputTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(CliBadInputTest, ExitsTwoWithOneLineAndWritesNothing) {
  const auto dir = ScratchDir("bad_" + GetParam().name);
  const auto out = dir / "out";
  testing::ExpectBadInput(RunCli(GetParam().input + " --out " + out.string()), GetParam().expected, out);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliBadInputTest,
    ::testing::Values(
        BadCase{"negative_mass", "simulate " + kPaper + " --set plant.m1=-1",
                 "paper_2dof.json: plant.m1: expected a finite number > 0, got -1"},
        BadCase{"unknown_key", "simulate " + kPaper + " --set plant.mass1=2",
                 "plant.mass1: unknown key (did you mean \"m1\"?)"},
        BadCase{"zero_period", "simulate " + kPaper + " --set simulation.control_period=0",
                 "simulation.control_period: expected a finite number > 0, got 0"},
        BadCase{"too_many_steps", "simulate " + kPaper + " --set simulation.t_final=1e5",
                 "more than max_steps"},
        BadCase{"unknown_controller", "simulate " + kPaper + " --controllers pdi",
                 "no controller \"pdi\""},
        BadCase{"missing_file", "simulate /nonexistent/problem.json", "cannot open the file"},
        BadCase{"malformed_json", "simulate " + SourcePath("tests/app/data/malformed.json"),
                 "malformed.json: malformed JSON: parse error"},
        BadCase{"bad_usage", "simulate", "problem is required"}),
    [](const auto& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace koopctl
