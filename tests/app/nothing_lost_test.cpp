// Nothing lost: every verb refuses an output path that is one of its inputs, or a folder that holds
// one, before it starts (exit 2, one line, every input unchanged), however the path is spelled.

#include <gtest/gtest.h>

#include <filesystem>

#include "cli_helpers.hpp"

namespace koopctl {
namespace {
namespace fs = std::filesystem;

using testing::ReadText;
using testing::RunCli;
using testing::ScratchDir;
using testing::SourcePath;

using testing::Write;

void ExpectRefused(const testing::CliResult& r, const std::string& named) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
}

// A small trajectory CSV, made by `collect` so that it is valid training data.
fs::path CollectData(const fs::path& dir) {
  const fs::path data = dir / "data.csv";
  const auto r = RunCli("collect " + SourcePath("problems/arm_collect.json") +
                        " --set collect.episodes=1 --set collect.samples=50 --out " + data.string());
  EXPECT_EQ(r.status, 0) << r.err;
  return data;
}

TEST(NothingLostTest, IdentifyRefusesToWriteTheModelOverItsData) {
  const fs::path dir = ScratchDir("lost_identify");
  const fs::path data = CollectData(dir);
  const std::string before = ReadText(data);
  const std::string config = SourcePath("problems/arm_identify.json");
  ExpectRefused(RunCli("identify " + data.string() + " --config " + config + " --out " + data.string()), "data.csv");
  // The same file through ./, .., a symlinked folder, and as the config.
  ExpectRefused(RunCli("identify " + data.string() + " --config " + config + " --out " + (dir / "." / "data.csv").string()),
                "data.csv");
  fs::create_directories(dir / "x");
  ExpectRefused(RunCli("identify " + data.string() + " --config " + config + " --out " +
                       (dir / "x" / ".." / "data.csv").string()),
                "data.csv");
  fs::create_directory_symlink(dir, dir / "link");
  ExpectRefused(RunCli("identify " + data.string() + " --config " + config + " --out " + (dir / "link" / "data.csv").string()),
                "data.csv");
  fs::copy_file(config, dir / "ident.json");
  const std::string config_before = ReadText(dir / "ident.json");
  ExpectRefused(RunCli("identify " + data.string() + " --config " + (dir / "ident.json").string() + " --out " +
                       (dir / "ident.json").string()),
                "ident.json");
  EXPECT_EQ(ReadText(data), before);
  EXPECT_EQ(ReadText(dir / "ident.json"), config_before);
}

TEST(NothingLostTest, CollectRefusesToWriteOverItsProblem) {
  const fs::path dir = ScratchDir("lost_collect");
  fs::copy_file(SourcePath("problems/arm_collect.json"), dir / "p.json");
  const std::string before = ReadText(dir / "p.json");
  ExpectRefused(RunCli("collect " + (dir / "p.json").string() + " --out " + (dir / "p.json").string()), "p.json");
  fs::create_directories(dir / "sub");
  ExpectRefused(RunCli("collect " + (dir / "p.json").string() + " --out " + (dir / "sub" / ".." / "." / "p.json").string()),
                "p.json");
  EXPECT_EQ(ReadText(dir / "p.json"), before);
}

TEST(NothingLostTest, SimulateRefusesTheFolderThatHoldsItsProblem) {
  // The problem is named report.json: simulate --out its folder would replace it with the report.
  const fs::path dir = ScratchDir("lost_simulate");
  fs::copy_file(SourcePath("problems/paper_2dof.json"), dir / "report.json");
  // paper_2dof.json names its model-space K relative to itself.
  fs::create_directories(dir / "models");
  for (const auto& f : fs::directory_iterator(SourcePath("problems/models"))) fs::copy_file(f, dir / "models" / f.path().filename());
  const std::string before = ReadText(dir / "report.json");
  ExpectRefused(RunCli("simulate " + (dir / "report.json").string() + " --controllers pid --out " + dir.string()),
                "report.json");
  ExpectRefused(RunCli("simulate " + (dir / "report.json").string() + " --controllers pid --out " + (dir / "models" / "..").string()),
                "report.json");
  EXPECT_EQ(ReadText(dir / "report.json"), before);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 2);  // report.json, models
}

TEST(NothingLostTest, SimulateRefusesToReplaceAFileTheProblemReads) {
  // A piecewise-linear reference read from ref.csv, and --out the folder holding ref.csv.
  const fs::path dir = ScratchDir("lost_reference");
  fs::create_directories(dir / "refs");
  Write(dir / "refs" / "ref.csv", "t,q1,q2\n0,0,0\n1,0.5,0.5\n");
  Write(dir / "p.json", R"({"plant": {"type": "two_link_arm"}, "initial_state": {"q": [0, 0]},
    "reference": {"type": "piecewise_linear", "file": "refs/ref.csv"},
    "simulation": {"t_final": 1, "control_period": 1e-3}, "controllers": {"free": {"type": "none"}}})");
  ExpectRefused(RunCli("simulate " + (dir / "p.json").string() + " --out " + (dir / "refs").string()), "ref.csv");
  EXPECT_EQ(ReadText(dir / "refs" / "ref.csv"), "t,q1,q2\n0,0,0\n1,0.5,0.5\n");
  EXPECT_EQ(RunCli("simulate " + (dir / "p.json").string() + " --out " + (dir / "out").string()).status, 0);
}

TEST(NothingLostTest, ValidateTuneAndReproduceRefuseToo) {
  const fs::path dir = ScratchDir("lost_others");
  const fs::path data = CollectData(dir);
  const std::string before = ReadText(data);
  const std::string model = SourcePath("problems/models/paper_K.json");
  ExpectRefused(RunCli("validate " + model + " " + data.string() + " --out " + data.string()), "data.csv");
  fs::copy_file(SourcePath("problems/tune_pid.json"), dir / "tp.json");
  ExpectRefused(RunCli("tune " + (dir / "tp.json").string() + " --controller pid --out " + dir.string()), "tp.json");
  ExpectRefused(RunCli("reproduce --problem " + (dir / "tp.json").string() + " --out " + dir.string()), "tp.json");
  EXPECT_EQ(ReadText(data), before);
  EXPECT_EQ(ReadText(dir / "tp.json"), ReadText(SourcePath("problems/tune_pid.json")));
}

}  // namespace
}  // namespace koopctl
