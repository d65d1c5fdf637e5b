// End-to-end checks of `koopctl plot`: figures from a real simulate report are PNGs drawn by
// gnuplot, their scripts are reproducible bytes and re-run from the output folder, model-space
// and diverged runs are labelled, and bad input exits 2 (gnuplot missing exits 1) with one stderr
// line and nothing written.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>

#include "cli_helpers.hpp"
#include "koopctl/core/config.hpp"

namespace koopctl {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;
using testing::RunCli;
using testing::ScratchDir;
using testing::SourcePath;

using testing::kPaper;
const std::vector<std::string> kArmFigures{"tracking_q1", "tracking_q2", "error_q1",    "error_q2",
                                           "velocity_dq1", "velocity_dq2", "torque_tau1", "torque_tau2"};

// Two simulated seconds keep each simulate call well under a second.
fs::path Simulate(const std::string& name, const std::string& options) {
  const fs::path dir = ScratchDir("plot_sim_" + name);
  const auto r = RunCli("simulate " + kPaper + " --set simulation.t_final=2 " + options + " --out " +
                        dir.string());
  EXPECT_EQ(r.status, 0) << r.err;
  return dir;
}

using testing::Write;

TEST(CliPlotTest, WritesEveryFigureAsPngWithItsScript) {
  const fs::path sim = Simulate("pid_fosmc", "--controllers pid,fosmc");
  const fs::path out = ScratchDir("plot_figs") / "figures";
  const auto r = RunCli("plot " + (sim / "report.json").string() + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> expected = kArmFigures;
  expected.insert(expected.end(), {"surface_s1", "surface_s2"});  // FOSMC records s1, s2
  const std::string md = ReadText(out / "figures.md");
  for (const auto& name : expected) {
    const std::string png = ReadText(out / (name + ".png"));
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << name;
    const std::string gp = ReadText(out / (name + ".gp"));
    const bool surface = name.rfind("surface", 0) == 0;  // PID has no sliding surface
    EXPECT_EQ(gp.find("title 'pid'") != std::string::npos, !surface) << name;
    EXPECT_NE(gp.find("title 'fosmc'"), std::string::npos) << name;
    EXPECT_NE(md.find("(" + name + ".png)"), std::string::npos) << name;
  }
  // Nothing else: no scratch folder left beside the output.
  EXPECT_EQ(std::distance(fs::directory_iterator(out.parent_path()), fs::directory_iterator{}), 1);
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator{}),
            static_cast<long>(2 * expected.size() + 1));

  // The scripts are self-contained: re-run one from the output folder with gnuplot itself.
  fs::remove(out / "error_q1.png");
  const std::string rerun = "cd " + out.string() + " && gnuplot error_q1.gp 2>/dev/null";
  ASSERT_EQ(std::system(rerun.c_str()), 0);
  EXPECT_EQ(ReadText(out / "error_q1.png").substr(0, 4), "\x89PNG");

  // Same report, another output folder beside it: the same script bytes.
  const fs::path again = out.parent_path() / "again";
  ASSERT_EQ(RunCli("plot " + (sim / "report.json").string() + " --out " + again.string()).status, 0);
  for (const auto& name : expected) {
    EXPECT_EQ(ReadText(out / (name + ".gp")), ReadText(again / (name + ".gp"))) << name;
  }
  EXPECT_EQ(md, ReadText(again / "figures.md"));
}

TEST(CliPlotTest, LabelsModelSpaceAndDivergedRuns) {
  // At a 1 ms control period the FOSMC loop diverges (README), within the first two seconds.
  const fs::path sim = Simulate("model_diverged", "--controllers kfosmc_model_space,fosmc "
                                                  "--set simulation.control_period=1e-3");
  const Json report = Json::parse(ReadText(sim / "report.json"));
  ASSERT_EQ(report["runs"][1]["status"], "diverged");
  // Into the report's own folder: the CSVs then lie inside DIR.
  const auto r = RunCli("plot " + (sim / "report.json").string() + " --out " + sim.string());
  ASSERT_EQ(r.status, 0) << r.err;
  for (const auto& name : kArmFigures) {
    const std::string gp = ReadText(sim / (name + ".gp"));
    EXPECT_NE(gp.find("title 'kfosmc_model_space (model, not arm)'"), std::string::npos) << name;
    EXPECT_NE(gp.find("title 'fosmc (diverged at t = "), std::string::npos) << name;
    EXPECT_NE(gp.find("'kfosmc_model_space.csv' using"), std::string::npos) << name;
    EXPECT_EQ(ReadText(sim / (name + ".png")).substr(0, 4), "\x89PNG") << name;
  }
  EXPECT_NE(ReadText(sim / "figures.md").find("kfosmc_model_space (model, not arm)"), std::string::npos);
}

// A hand-written report: one run whose CSV is `csv` (or none when empty).
fs::path TinyReport(const fs::path& dir, const std::string& csv, const std::string& runs = "") {
  if (!csv.empty()) Write(dir / "a.csv", csv);
  Write(dir / "report.json",
        "{\"runs\": " + (runs.empty() ? "[{\"name\": \"a\", \"status\": \"ok\", \"trajectory\": \"a.csv\"}]" : runs) +
            "}\n");
  return dir / "report.json";
}

// A validate report whose longest-horizon prediction blew up (inf, written as null): it still
// plots, with a gap at that horizon.
TEST(CliPlotTest, ValidateReportWithANonFiniteErrorPlotsAGap) {
  const fs::path dir = ScratchDir("plot_validate_null");
  Write(dir / "validation.json",
        R"({"command": "validate", "names": ["q1", "q2"], "extra": {"kept": true},
            "per_horizon": [{"horizon": 1, "nrmse": [0.01, 0.02], "rmse": [1, 2]},
                            {"horizon": 50, "nrmse": [0.3, null]}]})");
  const auto r = RunCli("plot " + (dir / "validation.json").string() + " --out " + (dir / "figs").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string gp = ReadText(dir / "figs" / "nrmse_horizon.gp");
  EXPECT_NE(gp.find("\n1 0.01 0.02\n50 0.3 NaN\n"), std::string::npos) << gp;
  EXPECT_FALSE(fs::exists(dir / "figs" / "prediction_episode.png"));  // the report names no predictions CSV
}

const std::string kGoodCsv =
    "t,q1,q2,dq1,dq2,tau1,tau2,q1_ref,q2_ref\n0,0,0,0,0,0,0,0,0\n0.5,0.1,0.2,0.1,0.2,1,2,0.3,0.4\n";

struct BadPlot {
  std::string name, csv, runs, expected;
};

void PrintTo(const BadPlot& b, std::ostream* os) { *os << b.name; }

class CliPlotBadInputTest : public ::testing::TestWithParam<BadPlot> {};

TEST_P(CliPlotBadInputTest, ExitsTwoWithOneLineAndWritesNothing) {
  const fs::path dir = ScratchDir("plot_bad_" + GetParam().name);
  const fs::path report = GetParam().name == "missing_report"
                              ? dir / "none.json"
                              : TinyReport(dir, GetParam().csv, GetParam().runs);
  const fs::path out = dir / "deeper" / "figs";
  const auto r = RunCli("plot " + report.string() + " --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(GetParam().expected), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "deeper"));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliPlotBadInputTest,
    ::testing::Values(
        BadPlot{"missing_report", "", "", "none.json: cannot open the file"},
        BadPlot{"missing_csv", "", "", "report.json: runs[0].trajectory: cannot open the file"},
        BadPlot{"missing_column", "t,q1,q2,dq1,dq2,tau1,tau2,q1_ref\n0,0,0,0,0,0,0,0\n", "",
                "a.csv: missing column \"q2_ref\""},
        BadPlot{"no_runs", kGoodCsv, "[]", "report.json: runs: expected a non-empty array"},
        BadPlot{"no_trajectory", kGoodCsv, "[{\"name\": \"a\"}]",
                "report.json: runs[0].trajectory: missing"},
        BadPlot{"bad_acts_on", kGoodCsv,
                "[{\"name\": \"a\", \"trajectory\": \"a.csv\", \"acts_on\": \"robot\"}]",
                "runs[0].acts_on: expected one of \"arm\", \"model\", got \"robot\""}),
    [](const auto& param_info) { return param_info.param.name; });

TEST(CliPlotTest, MissingGnuplotExitsOneAndWritesNothing) {
  const fs::path dir = ScratchDir("plot_no_gnuplot");
  const fs::path report = TinyReport(dir, kGoodCsv);
  ::setenv("KOOPCTL_GNUPLOT", "/nonexistent/gnuplot", 1);
  const auto r = RunCli("plot " + report.string() + " --out " + (dir / "figs").string());
  ::unsetenv("KOOPCTL_GNUPLOT");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/gnuplot: cannot start the program"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "figs"));
}

TEST(CliPlotTest, FailingGnuplotExitsOneWithItsMessageAndWritesNothing) {
  // A stand-in that fails like gnuplot on its first figure, to check no partial output remains.
  const fs::path dir = ScratchDir("plot_failing_gnuplot");
  const fs::path report = TinyReport(dir, kGoodCsv);
  const fs::path fake = dir / "fake_gnuplot.sh";
  Write(fake,
        "#!/bin/sh\n"
        "case \"$*\" in *'set terminal'*) exit 0;; esac\n"
        "echo 'line 3: something broke' >&2\necho '   ^' >&2\nexit 1\n");
  fs::permissions(fake, fs::perms::owner_all);
  ::setenv("KOOPCTL_GNUPLOT", fake.c_str(), 1);
  const auto r = RunCli("plot " + report.string() + " --out " + (dir / "figs").string());
  ::unsetenv("KOOPCTL_GNUPLOT");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("tracking_q1.gp: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 3: something broke"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "figs"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 3);  // csv, json, sh
}

}  // namespace
}  // namespace koopctl
