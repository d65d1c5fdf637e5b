#pragma once
// Runs the koopctl executable as a user would and captures its exit status and stderr.

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

namespace koopctl::testing {

struct CliResult {
  int status = -1;
  std::string err;
};

inline std::filesystem::path ScratchDir(const std::string& name) {
  // Named after the source tree too: several checkouts may run their suites at once on one machine.
  const std::string tree = std::to_string(std::hash<std::string>{}(KOOPCTL_SOURCE_DIR) % 1000000);
  const auto dir = std::filesystem::temp_directory_path() / ("koopctl_test_" + tree + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// `args` is appended to the binary's path as it is (quote paths with spaces yourself). With `cwd`,
/// the command runs in that folder, as a user who gives relative paths.
inline CliResult RunCli(const std::string& args, const std::filesystem::path& cwd = {}) {
  // One file per process and call: ctest runs test cases in parallel processes.
  static int calls = 0;
  const auto err_file = std::filesystem::temp_directory_path() /
                        ("koopctl_test_stderr_" + std::to_string(::getpid()) + "_" +
                         std::to_string(calls++) + ".txt");
  const std::string command = (cwd.empty() ? "" : "cd '" + cwd.string() + "' && ") + std::string(KOOPCTL_BINARY) + " " +
                              args + " 2>" + err_file.string();
  const int raw = std::system(command.c_str());
  CliResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.err = ReadText(err_file);
  std::filesystem::remove(err_file);
  return r;
}

/// One bad-input case of a parameterized test: `input` is what the case feeds the command
/// (arguments, or a file's content), `expected` a part of the one stderr line.
struct BadCase {
  std::string name, input, expected;
};
inline void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

/// Bad input: exit status 2, exactly one line on stderr that contains `expected`, and nothing
/// written at `out`.
inline void ExpectBadInput(const CliResult& r, const std::string& expected, const std::filesystem::path& out) {
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out)) << out;
}

inline std::string SourcePath(const std::string& relative) {
  return std::string(KOOPCTL_SOURCE_DIR) + "/" + relative;
}

inline const std::string kPaper = SourcePath("problems/paper_2dof.json");

/// Writes `text` to `path` as it is, creating its folder.
inline void Write(const std::filesystem::path& path, const std::string& text) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

}  // namespace koopctl::testing
