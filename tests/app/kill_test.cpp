// Outputs stay whole when the process dies: `simulate` is SIGKILLed while it commits a large
// report over an older one, at several moments of the commit, and every destination file is then
// either the old file or the new one, byte for byte (io::OutputSet writes hidden temporaries and
// renames them into place). report.json is the set's mark: when it is there, the whole set is
// the one it belongs to, old or new; a kill between the first and the last rename leaves no
// report.json.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <filesystem>
#include <map>
#include <thread>

#include "cli_helpers.hpp"

namespace koopctl {
namespace {
namespace fs = std::filesystem;

using testing::ReadText;
using testing::ScratchDir;
using testing::SourcePath;

const char* kFiles[] = {"report.json", "pid.csv", "free.csv"};

// A large report: two runs recorded at every 0.1 ms sample over 10 s (about 2 x 25 MB of CSV).
// `variant` changes the initial velocity, so that every file differs between variants.
std::vector<std::string> Args(const fs::path& out, int variant) {
  const std::string dq = std::to_string(0.1 * variant);
  return {KOOPCTL_BINARY, "simulate", SourcePath("problems/paper_2dof.json"), "--controllers", "pid,free",
          "--set", "simulation.t_final=10", "--set", "simulation.record_period=1e-4",
          "--set", "initial_state.dq=[" + dq + "," + dq + "]", "--out", out.string()};
}

pid_t Spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::cout.flush();  // the child must not inherit (and later flush) buffered test output
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    // stdout/stderr to /dev/null: the child must not write into the test's output.
    ::freopen("/dev/null", "w", stdout);
    ::freopen("/dev/null", "w", stderr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

int RunToEnd(const std::vector<std::string>& args) {
  const pid_t pid = Spawn(args);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool HasTemporary(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().filename().string().find(".koopctl-tmp-") != std::string::npos) return true;
  }
  return false;
}

std::map<std::string, std::string> Contents(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const char* f : kFiles) out[f] = ReadText(dir / f);
  return out;
}

TEST(KillTest, AKilledCommitLeavesEveryFileOldOrNewAndWhole) {
  const fs::path dir = ScratchDir("kill");
  ASSERT_EQ(RunToEnd(Args(dir / "old", 0)), 0);
  ASSERT_EQ(RunToEnd(Args(dir / "new", 1)), 0);
  const auto old_files = Contents(dir / "old"), new_files = Contents(dir / "new");
  for (const char* f : kFiles) ASSERT_TRUE(old_files.at(f) != new_files.at(f)) << f;

  // Kill at several moments after the first temporary appears, spread over the commit as it took
  // in an undisturbed run: during the writes, around the renames, after the exit. At least one
  // kill must land inside the commit, or the test proved nothing.
  const auto commit_time = [&](const fs::path& target, double fraction, bool* exited) {
    fs::create_directories(target);
    for (const char* f : kFiles) fs::copy_file(dir / "old" / f, target / f, fs::copy_options::overwrite_existing);
    const pid_t pid = Spawn(Args(target, 1));
    int status = 0;
    *exited = false;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!HasTemporary(target) && std::chrono::steady_clock::now() < deadline) {
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        *exited = true;
        return 0.0;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    const auto start = std::chrono::steady_clock::now();
    if (fraction < 0) {  // measure: let it finish
      ::waitpid(pid, &status, 0);
      *exited = true;
    } else {
      std::this_thread::sleep_for(std::chrono::duration<double>(fraction));
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      *exited = !WIFSIGNALED(status);
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  bool exited = false;
  const double commit = commit_time(dir / "measure", -1, &exited);
  ASSERT_TRUE(Contents(dir / "measure") == new_files);
  int killed_in_commit = 0;
  for (const double fraction : {0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 3.0}) {
    const fs::path target = dir / ("target_" + std::to_string(static_cast<int>(100 * fraction)));
    commit_time(target, fraction * commit, &exited);
    killed_in_commit += !exited;
    const int delay_ms = static_cast<int>(1000 * fraction * commit);
    const auto found = Contents(target);
    const bool marked = fs::exists(target / "report.json");
    int fresh = 0;
    for (const char* f : kFiles) {
      if (!marked && std::string(f) == "report.json") continue;
      const bool whole = found.at(f) == old_files.at(f) || found.at(f) == new_files.at(f);
      EXPECT_TRUE(whole) << f << " after a kill " << delay_ms << " ms into the commit: " << found.at(f).size()
                         << " bytes, old " << old_files.at(f).size() << ", new " << new_files.at(f).size();
      fresh += found.at(f) == new_files.at(f);
    }
    std::cout << "kill " << delay_ms << " ms after the first temporary (commit " << static_cast<int>(1000 * commit)
              << " ms): " << (exited ? "had exited" : "killed") << ", " << fresh << " of 3 files new"
              << (marked ? "" : ", no report.json") << (HasTemporary(target) ? ", a temporary left" : "") << "\n";
    // A report present means its whole set: every file old with the old report, new with the new.
    if (marked) {
      const bool report_new = found.at("report.json") == new_files.at("report.json");
      EXPECT_TRUE(found == (report_new ? new_files : old_files)) << delay_ms << " ms: " << fresh << " of 3 files new";
    }
    // Killed or not, the process never leaves the set without its report once it has exited.
    if (exited) {
      EXPECT_TRUE(marked) << delay_ms;
    }
  }
  EXPECT_GE(killed_in_commit, 1);
  fs::remove_all(dir);  // about 0.5 GB
}

}  // namespace
}  // namespace koopctl
