// The malformed-input corpus (tests/malformed, listed in cases.json): every format (problem files
// with their collect, tuning and reference blocks, JSON syntax, identification configs, trajectory
// CSVs, model files, reports, MATLAB files) through every verb that reads it. Each case must exit
// 2 with exactly one stderr line that names the file and the key or row, write nothing, and take
// under a second. The expectations are fragments (a key path, "line 5"), not whole messages, so
// that wording can change.
//
// A case: {"file": path under tests/malformed, "run": the arguments, "expect": a fragment,
// "names": the file the message must name (default: the case's own file name)}. In "run", {file}
// is the case, {out} an output path in an empty scratch folder, and {data}, {config}, {model}
// valid inputs from tests/malformed/valid, {root} tests/malformed itself (outputs that would land
// on an input; refused before anything is written). "Under a second" is CPU time. Messages are
// also at most 400 characters, however long the input they quote.

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <set>

#include "cli_helpers.hpp"
#include "koopctl/core/config.hpp"

namespace koopctl {
namespace {
namespace fs = std::filesystem;

struct MalformedCase {
  std::string file, run, expect, names;
};
void PrintTo(const MalformedCase& c, std::ostream* os) { *os << c.file; }

const std::string kRoot = testing::SourcePath("tests/malformed");

std::vector<MalformedCase> LoadCases() {
  std::vector<MalformedCase> cases;
  for (const auto& c : ReadJsonFile(kRoot + "/cases.json")) {
    const std::string file = c["file"].get<std::string>();
    cases.push_back({file, c["run"].get<std::string>(), c["expect"].get<std::string>(),
                     c.contains("names") ? c["names"].get<std::string>() : fs::path(file).filename().string()});
  }
  return cases;
}

std::string Substitute(std::string text, const std::string& key, const std::string& value) {
  for (size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size())) {
    text.replace(at, key.size(), value);
  }
  return text;
}

double ChildCpuSeconds() {
  rusage usage{};
  ::getrusage(RUSAGE_CHILDREN, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

class MalformedInputTest : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(MalformedInputTest, ExitsTwoWithOneLineNamingFileAndKeyAndWritesNothing) {
  const MalformedCase& c = GetParam();
  // Named after the test (unique; several cases may share a file), for ctest's parallel runs.
  std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  for (char& ch : name) ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  const fs::path scratch = testing::ScratchDir("malformed_" + name);
  std::string args = Substitute(c.run, "{file}", kRoot + "/" + c.file);
  args = Substitute(args, "{out}", (scratch / "out").string());
  args = Substitute(args, "{data}", kRoot + "/valid/data.csv");
  args = Substitute(args, "{config}", kRoot + "/valid/ident.json");
  args = Substitute(args, "{model}", kRoot + "/valid/model.json");
  args = Substitute(args, "{root}", kRoot);

  // CPU time of the child processes (the shell and koopctl), not wall time: ctest runs cases in
  // parallel on a shared machine, and only the work koopctl does is the case's own.
  const double before = ChildCpuSeconds();
  const testing::CliResult r = testing::RunCli(args);
  const double seconds = ChildCpuSeconds() - before;

  EXPECT_EQ(r.status, 2) << r.err;  // not 1 (a library exception), not -1 (a crash)
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_LE(r.err.size(), 401u) << "a line of at most 400 characters: " << r.err;
  EXPECT_NE(r.err.find(c.names), std::string::npos) << "does not name " << c.names << ": " << r.err;
  EXPECT_NE(r.err.find(c.expect), std::string::npos) << "does not name " << c.expect << ": " << r.err;
  EXPECT_TRUE(fs::is_empty(scratch)) << "wrote into " << scratch;
#ifndef KOOPCTL_SANITIZED
  // Bad input is found before any real work. (Sanitized builds run several times slower.)
  EXPECT_LT(seconds, 1.0) << "CPU seconds";
#endif
  (void)seconds;
  fs::remove_all(scratch);
}

INSTANTIATE_TEST_SUITE_P(Corpus, MalformedInputTest, ::testing::ValuesIn(LoadCases()),
                         [](const auto& param_info) {
                           // The file's name, and the case's index when an earlier case has that file.
                           static const std::vector<MalformedCase> cases = LoadCases();
                           const auto first = std::find_if(cases.begin(), cases.end(), [&](const MalformedCase& c) {
                             return c.file == param_info.param.file;
                           });
                           std::string n = param_info.param.file;
                           for (char& ch : n) ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
                           if (static_cast<size_t>(first - cases.begin()) != param_info.index) n += "_" + std::to_string(param_info.index);
                           return n;
                         });

TEST(MalformedCorpusTest, CoversEveryFormatWithAtLeastSixtyCases) {
  const auto cases = LoadCases();
  EXPECT_GE(cases.size(), 60u);
  std::set<std::string> kinds, verbs;
  for (const auto& c : cases) {
    kinds.insert(c.file.substr(0, c.file.find('/')));
    verbs.insert(c.run.substr(0, c.run.find(' ')));
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"csv", "identify", "json", "mat", "model", "problem", "report", "special"}));
  EXPECT_EQ(verbs,
            (std::set<std::string>{"collect", "identify", "plot", "reproduce", "select", "simulate", "sweep", "tune", "validate"}));
}

}  // namespace
}  // namespace koopctl
