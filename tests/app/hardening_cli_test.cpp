// Issue 22 through the CLI, where the corpus (tests/malformed) cannot reach: special files made at
// run time, a previous output that a failed run must keep, inputs that must stay unchanged, and
// seeds that must reach the data exactly.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdint>
#include <filesystem>

#include "cli_helpers.hpp"
#include "koopctl/core/config.hpp"

namespace koopctl {
namespace {
namespace fs = std::filesystem;

const std::string kCorpus = testing::SourcePath("tests/malformed");

/// As testing::RunCli, killed after 20 s: a command that waits on a FIFO fails instead of hanging.
/// (RunCli runs `koopctl ARGS` through the shell; here its first command is a harmless --version.)
testing::CliResult RunBounded(const std::string& args) {
  return testing::RunCli("--version >/dev/null; exec timeout 20 " KOOPCTL_BINARY " " + args);
}

void ExpectRefused(const testing::CliResult& r, const std::string& expected) {
  EXPECT_EQ(r.status, 2) << r.err;
  const long lines = std::count(r.err.begin(), r.err.end(), '\n');
  EXPECT_TRUE(lines >= 1 && lines <= 3) << r.err;
  EXPECT_LE(r.err.size(), 401u) << r.err;
  EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
}

TEST(HardeningCliTest, AFifoIsNamedAsOneInsteadOfReadForever) {
  const fs::path dir = testing::ScratchDir("hardening_fifo");
  const fs::path fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string f = fifo.string(), out = (dir / "out").string();
  ExpectRefused(RunBounded("identify " + f + " --config " + kCorpus + "/valid/ident.json --out " + out + ".json"), f + ": is a FIFO");
  ExpectRefused(RunBounded("identify " + kCorpus + "/valid/data.csv --config " + f + " --out " + out + ".json"), f + ": is a FIFO");
  ExpectRefused(RunBounded("simulate " + f + " --out " + out), f + ": is a FIFO");
  ExpectRefused(RunBounded("validate " + f + " " + kCorpus + "/valid/data.csv --out " + out + ".json"), f + ": is a FIFO");
  EXPECT_FALSE(fs::exists(out)) << out;
  EXPECT_FALSE(fs::exists(out + ".json"));
  fs::remove_all(dir);
}

// A controller named twice once made the failed run delete the previous report.json.
TEST(HardeningCliTest, AFailedRunKeepsThePreviousOutputsWhole) {
  const fs::path dir = testing::ScratchDir("hardening_keep");
  const std::string problem = kCorpus + "/problem/collect_seed_negative.json", out = (dir / "out").string();
  ASSERT_EQ(testing::RunCli("simulate " + problem + " --controllers pid --out " + out).status, 0);
  const std::string report = testing::ReadText(dir / "out" / "report.json");
  const std::string csv = testing::ReadText(dir / "out" / "pid.csv");
  ASSERT_FALSE(report.empty());
  ExpectRefused(testing::RunCli("simulate " + problem + " --controllers pid,pid --out " + out), "\"pid\" is named twice");
  ExpectRefused(testing::RunCli("simulate " + problem + " --controllers pid,fosmc,pid --out " + out), "--controllers");
  EXPECT_EQ(testing::ReadText(dir / "out" / "report.json"), report);
  EXPECT_EQ(testing::ReadText(dir / "out" / "pid.csv"), csv);
  size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir / "out")) ++files;
  EXPECT_EQ(files, 2u);  // no temporaries, no partial outputs
  fs::remove_all(dir);
}

// Outputs that would land on an input are refused before anything is read or written.
TEST(HardeningCliTest, InputsStayUnchangedWhenAnOutputWouldReplaceThem) {
  const fs::path dir = testing::ScratchDir("hardening_inputs");
  fs::copy_file(kCorpus + "/valid/data.csv", dir / "data.csv");
  fs::copy_file(kCorpus + "/valid/ident.json", dir / "ident.json");
  const std::string data = testing::ReadText(dir / "data.csv"), ident = testing::ReadText(dir / "ident.json");
  const std::string d = (dir / "data.csv").string(), c = (dir / "ident.json").string();
  // The sidecar of --lifted (ident.json) is the config; --lifted is the data; --out is --lifted.
  ExpectRefused(testing::RunCli("identify " + d + " --config " + c + " --out " + (dir / "m.json").string() +
                                " --lifted " + (dir / "ident").string()),
                "its sidecar " + c + ")");
  ExpectRefused(testing::RunCli("identify " + d + " --config " + c + " --out " + (dir / "m.json").string() + " --lifted " + d),
                "--lifted " + d + ": is the input");
  ExpectRefused(testing::RunCli("identify " + d + " --config " + c + " --out " + (dir / "x.csv").string() + " --lifted " +
                                (dir / "x.csv").string()),
                "is also --out");
  EXPECT_EQ(testing::ReadText(dir / "data.csv"), data);
  EXPECT_EQ(testing::ReadText(dir / "ident.json"), ident);
  size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 2u);
  fs::remove_all(dir);
}

// Seeds are read exactly: 2^64 - 1 reaches the data and its sidecar unwrapped.
TEST(HardeningCliTest, ASeedOfSixtyFourBitsIsRecordedExactly) {
  const fs::path dir = testing::ScratchDir("hardening_seed");
  const std::string problem = kCorpus + "/problem/collect_seed_negative.json";
  const auto collect = [&](const std::string& seed, const std::string& name) {
    const std::string out = (dir / name).string();
    EXPECT_EQ(testing::RunCli("collect " + problem + " --set collect.seed=" + seed + " --out " + out).status, 0);
    return ReadJsonFile(out + ".json");
  };
  const Json max = collect("18446744073709551615", "max.csv"), one = collect("9223372036854775809", "half.csv");
  EXPECT_EQ(max["seed"].get<std::uint64_t>(), 18446744073709551615ull);
  EXPECT_EQ(one["seed"].get<std::uint64_t>(), 9223372036854775809ull);
  EXPECT_NE(testing::ReadText(dir / "max.csv"), testing::ReadText(dir / "half.csv"));  // different seeds, different data
  ExpectRefused(testing::RunCli("collect " + problem + " --set collect.seed=18446744073709551616 --out " +
                                (dir / "over.csv").string()),
                "collect.seed: expected an integer >= 0 and <= 18446744073709551615");
  EXPECT_FALSE(fs::exists(dir / "over.csv"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace koopctl
