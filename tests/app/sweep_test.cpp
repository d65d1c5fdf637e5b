// `koopctl sweep` as a user runs it: the rows are the problem's sampler's draws and the metrics
// and cost that `simulate` reports for the same scenario; the summary is the statistics of the
// rows; the files are the same bytes for every thread count; --quiet silences the progress.
// (The MPI runs, -np 2 and 3 against one process, are tests/app/mpi_sweep_test.sh.)

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "cli_helpers.hpp"
#include "koopctl/core/config.hpp"
#include "koopctl/core/random.hpp"

namespace koopctl {
namespace {
namespace fs = std::filesystem;

const std::string kSweepProblem = testing::SourcePath("tests/app/data/sweep_small.json");

struct SweepCsv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string Cell(size_t row, const std::string& column) const {
    const auto it = std::find(header.begin(), header.end(), column);
    EXPECT_NE(it, header.end()) << column;
    return it == header.end() ? "" : rows[row][static_cast<size_t>(it - header.begin())];
  }
  double Number(size_t row, const std::string& column) const { return std::stod(Cell(row, column)); }
};

std::vector<std::string> SplitSweepLine(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

SweepCsv ReadSweepCsv(const fs::path& file) {
  std::stringstream in(testing::ReadText(file));
  SweepCsv csv;
  std::string line;
  std::getline(in, line);
  csv.header = SplitSweepLine(line);
  while (std::getline(in, line)) {
    csv.rows.push_back(SplitSweepLine(line));
    EXPECT_EQ(csv.rows.back().size(), csv.header.size()) << line;
  }
  return csv;
}

std::map<std::string, std::string> FolderBytes(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) files[entry.path().filename().string()] = testing::ReadText(entry.path());
  return files;
}

testing::CliResult RunSweep(const std::string& args, const fs::path& out) {
  return testing::RunCli("sweep " + kSweepProblem + " " + args + " --out " + out.string());
}

TEST(SweepTest, RowsAreTheSamplersDrawsAndSimulatesMetrics) {
  const fs::path dir = testing::ScratchDir("sweep_rows");
  const auto r = RunSweep("--scenarios 3 --seed 9 --controllers pid,fosmc --quiet", dir / "out");
  ASSERT_EQ(r.status, 0) << r.err;
  const SweepCsv csv = ReadSweepCsv(dir / "out" / "scenarios.csv");
  ASSERT_EQ(csv.rows.size(), 6u);  // 3 scenarios x 2 controllers, scenario-major
  for (size_t k = 0; k < 3; ++k) {
    // The draws, independently: scenario k draws each range component in order from
    // Rng(SubSeed(seed, k)) (tune/scenarios.hpp).
    Rng rng(SubSeed(9, k));
    const double m2 = rng.Uniform(0.8, 1.6), b1 = rng.Uniform(0, 0.5), b2 = rng.Uniform(0, 0.5);
    const double d1 = rng.Uniform(-5, 5), d2 = rng.Uniform(-2.5, 2.5);
    for (size_t c = 0; c < 2; ++c) {
      const size_t row = 2 * k + c;
      EXPECT_EQ(csv.Cell(row, "scenario"), std::to_string(k));
      EXPECT_EQ(csv.Cell(row, "name"), "sample_" + std::to_string(k));
      EXPECT_EQ(csv.Cell(row, "controller"), c == 0 ? "pid" : "fosmc");
      EXPECT_EQ(csv.Number(row, "plant.m2"), m2);
      EXPECT_EQ(csv.Number(row, "plant.friction.viscous_1"), b1);
      EXPECT_EQ(csv.Number(row, "plant.friction.viscous_2"), b2);
      EXPECT_EQ(csv.Number(row, "disturbance.value_1"), d1);
      EXPECT_EQ(csv.Number(row, "disturbance.value_2"), d2);
    }
  }
  // Scenario 2's FOSMC row against `simulate` of the same overrides.
  const size_t row = 5;
  const auto num = [](double v) { return Json(v).dump(); };
  const std::string sets = " --set plant.m2=" + num(csv.Number(row, "plant.m2")) + " --set plant.friction.viscous=[" +
                           num(csv.Number(row, "plant.friction.viscous_1")) + "," +
                           num(csv.Number(row, "plant.friction.viscous_2")) + "] --set disturbance.value=[" +
                           num(csv.Number(row, "disturbance.value_1")) + "," +
                           num(csv.Number(row, "disturbance.value_2")) + "]";
  const auto s = testing::RunCli("simulate " + kSweepProblem + " --controllers fosmc" + sets + " --out " + (dir / "sim").string());
  ASSERT_EQ(s.status, 0) << s.err;
  const Json run = ReadJsonFile(dir / "sim" / "report.json")["runs"][0];
  const Json& m = run["metrics"];
  EXPECT_EQ(csv.Cell(row, "status"), run["status"].get<std::string>());
  for (const char* key : {"iae", "ise", "itae", "rmse", "effort", "max_abs_torque", "torque_variation", "oscillation"}) {
    for (int j = 0; j < 2; ++j) {
      EXPECT_EQ(csv.Number(row, std::string(key) + "_" + std::to_string(j + 1)), m[key][j].get<double>()) << key;
    }
  }
  EXPECT_EQ(csv.Number(row, "error_at_0.25_2"), m["error_at"]["0.25"][1].get<double>());
  // tune/cost.hpp: J = Σ ise + 1e-4 Σ effort for a run that completed.
  const double cost = m["ise"][0].get<double>() + m["ise"][1].get<double>() +
                      1e-4 * (m["effort"][0].get<double>() + m["effort"][1].get<double>());
  EXPECT_NEAR(csv.Number(row, "cost"), cost, 1e-12 * cost);
  EXPECT_EQ(csv.Number(row, "divergence_cost"), 0);
}

TEST(SweepTest, SummaryIsTheStatisticsOfTheRows) {
  const fs::path dir = testing::ScratchDir("sweep_summary");
  const auto r = RunSweep("--controllers pid,fosmc --quiet", dir / "out");
  ASSERT_EQ(r.status, 0) << r.err;
  const SweepCsv csv = ReadSweepCsv(dir / "out" / "scenarios.csv");
  const Json summary = ReadJsonFile(dir / "out" / "summary.json");
  EXPECT_EQ(summary["seed"], 3);
  EXPECT_EQ(summary["scenario_count"], 5);
  for (const std::string controller : {"pid", "fosmc"}) {
    for (const std::string column : {"ise_1", "effort_2", "error_at_0.25_1", "cost"}) {
      std::vector<double> v;
      for (size_t row = 0; row < csv.rows.size(); ++row) {
        if (csv.Cell(row, "controller") == controller) v.push_back(csv.Number(row, column));
      }
      ASSERT_EQ(v.size(), 5u);
      const Json& stats = summary["per_controller"][controller]["columns"][column];
      double mean = 0;
      for (const double x : v) mean += x / 5;
      double var = 0;
      for (const double x : v) var += (x - mean) * (x - mean) / 4;
      const bool signed_error = column.rfind("error_at", 0) == 0;
      double worst = 0;
      for (const double x : v) worst = std::max(worst, signed_error ? std::abs(x) : x);
      std::vector<double> sorted = v;
      std::sort(sorted.begin(), sorted.end());
      EXPECT_EQ(stats["n"], 5);
      EXPECT_NEAR(stats["mean"].get<double>(), mean, 1e-12 * std::abs(mean)) << controller << " " << column;
      EXPECT_NEAR(stats["std"].get<double>(), std::sqrt(var), 1e-9 * std::sqrt(var)) << controller << " " << column;
      EXPECT_EQ(stats["p50"].get<double>(), sorted[2]);  // n = 5: the middle value
      // p95 at 0.95 * 4 = 3.8 between the 4th and 5th values; p5 at 0.2 between the 1st and 2nd.
      EXPECT_NEAR(stats["p95"].get<double>(), sorted[3] + 0.8 * (sorted[4] - sorted[3]), 1e-12 * std::abs(sorted[4]) + 1e-300);
      EXPECT_NEAR(stats["p5"].get<double>(), sorted[0] + 0.2 * (sorted[1] - sorted[0]), 1e-12 * std::abs(sorted[1]) + 1e-300);
      EXPECT_EQ(stats["worst"].get<double>(), worst);
    }
    EXPECT_EQ(summary["per_controller"][controller]["runs"], 5);
  }
  // A box plot per metric, with its script and PNG.
  for (const char* name : {"box_cost", "box_ise", "box_error_at_0.25"}) {
    EXPECT_TRUE(fs::exists(dir / "out" / (std::string(name) + ".png"))) << name;
    EXPECT_TRUE(fs::exists(dir / "out" / (std::string(name) + ".gp"))) << name;
  }
}

TEST(SweepTest, SameBytesForAnyThreadCountAndProgressUnlessQuiet) {
  const fs::path dir = testing::ScratchDir("sweep_threads");
  const auto one = RunSweep("--threads 1", dir / "one");  // pid, fosmc, kfosmc
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_NE(one.err.find("sweep: run 15/15"), std::string::npos) << one.err;
  const auto three = RunSweep("--threads 3 --quiet", dir / "three");
  ASSERT_EQ(three.status, 0) << three.err;
  EXPECT_EQ(three.err, "");
  const auto a = FolderBytes(dir / "one"), b = FolderBytes(dir / "three");
  EXPECT_GT(a.size(), 10u);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, bytes] : a) EXPECT_TRUE(b.count(name) && b.at(name) == bytes) << name;
}

TEST(SweepTest, AnInlineRecipeIsIdentifiedOnceOnTheNominalPlant) {
  const fs::path dir = testing::ScratchDir("sweep_recipe");
  const auto r = RunSweep("--controllers kfosmc --scenarios 2 --quiet", dir / "out");
  ASSERT_EQ(r.status, 0) << r.err;
  const Json summary = ReadJsonFile(dir / "out" / "summary.json");
  EXPECT_EQ(summary["outputs"]["models"], Json({{"kfosmc", "kfosmc_model.json"}}));
  // The model `simulate` identifies from the same recipe on the nominal problem.
  const auto s = testing::RunCli("simulate " + kSweepProblem + " --controllers kfosmc --out " + (dir / "sim").string());
  ASSERT_EQ(s.status, 0) << s.err;
  Json swept = ReadJsonFile(dir / "out" / "kfosmc_model.json"), simulated = ReadJsonFile(dir / "sim" / "kfosmc_model.json");
  swept["fit"].erase("timing");
  simulated["fit"].erase("timing");
  EXPECT_EQ(swept, simulated);
  EXPECT_EQ(ReadSweepCsv(dir / "out" / "scenarios.csv").rows.size(), 2u);
}

TEST(SweepTest, AMetricNoRunReachedHasEmptyCellsAndNoBoxPlot) {
  const fs::path dir = testing::ScratchDir("sweep_no_value");
  // Every run ends at 0.1 s, before the error time 0.25 s.
  const auto r = RunSweep("--controllers pid --scenarios 2 --set simulation.t_final=0.1 --quiet", dir / "out");
  ASSERT_EQ(r.status, 0) << r.err;
  const SweepCsv csv = ReadSweepCsv(dir / "out" / "scenarios.csv");
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_EQ(csv.Cell(0, "error_at_0.25_1"), "");
  EXPECT_EQ(ReadJsonFile(dir / "out" / "summary.json")["per_controller"]["pid"]["columns"]["error_at_0.25_1"], Json({{"n", 0}}));
  EXPECT_FALSE(fs::exists(dir / "out" / "box_error_at_0.25.png"));
  EXPECT_TRUE(fs::exists(dir / "out" / "box_ise.png"));
}

TEST(SweepTest, AFailingScenarioIsNamedAndNothingIsWritten) {
  const fs::path dir = testing::ScratchDir("sweep_fails");
  // The third listed scenario cannot be built: a negative mass.
  const auto r = RunSweep(
      "--quiet --set 'scenarios={\"list\": [{\"name\": \"a\"}, {\"name\": \"b\"}, {\"name\": \"heavy\", \"set\": [\"plant.m2=-1\"]}]}'",
      dir / "out");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("scenarios[2] (heavy)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("m2"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace koopctl
