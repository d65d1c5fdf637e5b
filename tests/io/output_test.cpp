// io::GuardOutputs (no output may be or contain an input, compared as real paths) and
// io::OutputSet (atomic commit).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "koopctl/core/error.hpp"
#include "koopctl/io/output.hpp"

namespace koopctl::io {
namespace {
namespace fs = std::filesystem;

fs::path ScratchWithInput(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("koopctl_output_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "sub");
  std::ofstream(dir / "sub" / "data.csv") << "t\n0\n";
  return dir;
}

bool Refused(const std::vector<fs::path>& inputs, const std::vector<OutputPath>& outputs) {
  try {
    GuardOutputs(inputs, outputs);
  } catch (const InputError&) {
    return true;
  }
  return false;
}

TEST(GuardOutputsTest, RefusesAnOutputThatIsAnInputUnderAnySpelling) {
  const fs::path dir = ScratchWithInput("same");
  const fs::path data = dir / "sub" / "data.csv";
  EXPECT_TRUE(Refused({data}, {data}));
  EXPECT_TRUE(Refused({data}, {dir / "sub" / "." / "data.csv"}));
  EXPECT_TRUE(Refused({data}, {dir / "sub" / ".." / "sub" / "data.csv"}));
  fs::create_symlink(dir / "sub", dir / "link");
  EXPECT_TRUE(Refused({data}, {dir / "link" / "data.csv"}));
  fs::create_hard_link(data, dir / "hard.csv");
  EXPECT_TRUE(Refused({data}, {dir / "hard.csv"}));
  fs::remove_all(dir);
}

TEST(GuardOutputsTest, RefusesAFolderThatContainsAnInput) {
  const fs::path dir = ScratchWithInput("folder");
  const fs::path data = dir / "sub" / "data.csv";
  EXPECT_TRUE(Refused({data}, {dir / "sub"}));
  EXPECT_TRUE(Refused({data}, {dir / "sub/"}));
  EXPECT_TRUE(Refused({data}, {dir}));
  fs::create_symlink(dir / "sub", dir / "link");
  EXPECT_TRUE(Refused({dir / "link" / "data.csv"}, {dir / "sub"}));
  try {
    GuardOutputs({data}, {dir / "sub"});
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--out " + (dir / "sub").string() + ": contains the input " + data.string()), std::string::npos) << m;
  }
  fs::remove_all(dir);
}

TEST(GuardOutputsTest, AcceptsOutputsBesideOrBelowTheInputs) {
  const fs::path dir = ScratchWithInput("accept");
  const fs::path data = dir / "sub" / "data.csv";
  EXPECT_FALSE(Refused({data}, {dir / "sub" / "model.json"}));
  EXPECT_FALSE(Refused({data}, {dir / "sub" / "out"}));
  EXPECT_FALSE(Refused({data}, {dir / "su"}));        // a prefix of the name, not a parent folder
  EXPECT_FALSE(Refused({data}, {dir / "sub2"}));
  EXPECT_FALSE(Refused({data}, {dir / "new" / "x"}));  // does not exist yet
  fs::remove_all(dir);
}

TEST(OutputSetTest, CommitReplacesFilesWholeAndLeavesNoTemporaries) {
  const fs::path dir = ScratchWithInput("commit");
  std::ofstream(dir / "a.txt") << "old";
  OutputSet out;
  out.Add(dir / "a.txt", "new");
  out.Add(dir / "deeper" / "b.txt", "bee");
  out.Commit();
  std::ifstream a(dir / "a.txt"), b(dir / "deeper" / "b.txt");
  std::string sa, sb;
  a >> sa;
  b >> sb;
  EXPECT_EQ(sa, "new");
  EXPECT_EQ(sb, "bee");
  int entries = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) entries += e.path().filename().string()[0] == '.';
  EXPECT_EQ(entries, 0);
  fs::remove_all(dir);
}

TEST(OutputSetTest, NothingAppearsBeforeCommit) {
  const fs::path dir = ScratchWithInput("nothing");
  {
    OutputSet out;
    out.Add(dir / "never.txt", "x");
  }
  EXPECT_FALSE(fs::exists(dir / "never.txt"));
  fs::remove_all(dir);
}

std::string Text(const fs::path& path) {
  std::ifstream in(path);
  std::string s;
  in >> s;
  return s;
}

// A commit that stops between its renames (here: the second destination is a folder, so its rename
// fails, as a kill there would stop it) leaves the first file new and no mark, never the old mark
// beside a new file. The kill test cannot aim at that window: the renames take microseconds.
TEST(OutputSetTest, ACommitStoppedBetweenRenamesLeavesNoMark) {
  const fs::path dir = ScratchWithInput("mark");
  std::ofstream(dir / "a.txt") << "old";
  std::ofstream(dir / "report.json") << "old";
  fs::create_directories(dir / "b.txt" / "in_the_way");
  OutputSet out;
  out.Add(dir / "a.txt", "new");
  out.Add(dir / "b.txt", "new");
  out.Add(dir / "report.json", "new");
  EXPECT_THROW(out.Commit(), RunError);
  EXPECT_EQ(Text(dir / "a.txt"), "new");
  EXPECT_FALSE(fs::exists(dir / "report.json"));
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
  fs::remove_all(dir);
}

TEST(OutputSetTest, TheMarkIsReplacedLast) {
  const fs::path dir = ScratchWithInput("mark_ok");
  std::ofstream(dir / "report.json") << "old";
  OutputSet out;
  out.Add(dir / "a.txt", "new");
  out.Add(dir / "report.json", "new");
  out.Commit();
  EXPECT_EQ(Text(dir / "a.txt"), "new");
  EXPECT_EQ(Text(dir / "report.json"), "new");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace koopctl::io
