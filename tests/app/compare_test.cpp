// CompareTrees: a regenerated reproduction against a committed one, within tolerances; the
// committed results/paper against copies of itself with one number, line, key or file changed.

#include "koopctl/app/compare.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_helpers.hpp"
#include "koopctl/core/error.hpp"

namespace koopctl::app {
namespace {

namespace fs = std::filesystem;
using koopctl::testing::ReadText;
using koopctl::testing::ScratchDir;

const fs::path kCommitted = fs::path(KOOPCTL_SOURCE_DIR) / "results" / "paper";

using testing::Write;

// A copy of results/paper whose `file` has `from` replaced by `to` (once).
fs::path EditedCopy(const std::string& name, const std::string& file, const std::string& from, const std::string& to) {
  const fs::path dir = ScratchDir("compare_" + name) / "paper";
  fs::copy(kCommitted, dir, fs::copy_options::recursive);
  if (!file.empty()) {
    std::string text = ReadText(dir / file);
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from << " not in " << file;
    Write(dir / file, text.replace(at, from.size(), to));
  }
  return dir;
}

TEST(CompareTreesTest, TheCommittedTreeEqualsItsCopy) {
  const TreeComparison c = CompareTrees(kCommitted, EditedCopy("same", "", "", ""));
  EXPECT_TRUE(c.ok());
  EXPECT_EQ(c.within_tolerance, 0);
  EXPECT_EQ(c.not_compared, 18);  // the PNG figures
  EXPECT_GT(c.identical, 50);
  EXPECT_EQ(c.max_relative, 0.0);
}

// The first row of train.csv: 1.097395730147655 moved in its last digits (relative 5e-15), and by 1e-6.
TEST(CompareTreesTest, NumbersInACsvAgreeWithinTheTolerance) {
  const std::string file = "identification/train.csv";
  const TreeComparison near = CompareTrees(kCommitted, EditedCopy("near", file, "1.097395730147655", "1.09739573014766"));
  EXPECT_TRUE(near.ok()) << near.differences.front();
  EXPECT_EQ(near.within_tolerance, 1);
  EXPECT_NEAR(near.max_relative, 4.6e-15, 1e-15);
  EXPECT_EQ(near.max_relative_where, file + ": line 2");

  const TreeComparison far = CompareTrees(kCommitted, EditedCopy("far", file, "1.097395730147655", "1.097396830147655"));
  ASSERT_EQ(far.differences.size(), 1u);
  EXPECT_EQ(far.differences[0], file + ": line 2: 1.097396830147655, the reference has 1.097395730147655");
  // A looser tolerance accepts it.
  EXPECT_TRUE(CompareTrees(kCommitted, EditedCopy("far_loose", file, "1.097395730147655", "1.097396830147655"),
                           {1e-5, 0})
                  .ok());
}

TEST(CompareTreesTest, TextBetweenTheNumbersMustBeEqual) {
  const TreeComparison c = CompareTrees(kCommitted, EditedCopy("text", "claims.md", "| ", "|  "));
  ASSERT_EQ(c.differences.size(), 1u);
  EXPECT_NE(c.differences[0].find("claims.md: line "), std::string::npos) << c.differences[0];
}

TEST(CompareTreesTest, JsonIsComparedByKeysAndValues) {
  // Reordered whitespace is the same JSON: only values count.
  const fs::path spaced = EditedCopy("json_space", "report.json", "{", "{ ");
  EXPECT_TRUE(CompareTrees(kCommitted, spaced).ok());
  const fs::path renamed = EditedCopy("json_key", "reproduction.json", "\"claims\"", "\"claimz\"");
  const TreeComparison c = CompareTrees(kCommitted, renamed);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.differences[0].find("reproduction.json: /: no key 'claims'"), std::string::npos) << c.differences[0];
}

// A tree written elsewhere names the same problem file by another relative path.
TEST(CompareTreesTest, RelativePathsAreComparedByTheFileTheyName) {
  const fs::path base = ScratchDir("compare_paths");
  Write(base / "inputs" / "model.json", "{}");
  Write(base / "ref" / "a" / "p.json", R"({"model": "../../inputs/model.json"})");
  Write(base / "deep" / "got" / "a" / "p.json", R"({"model": "../../../inputs/model.json"})");
  EXPECT_TRUE(CompareTrees(base / "ref", base / "deep" / "got").ok());
  Write(base / "inputs" / "other.json", "{}");
  Write(base / "deep" / "got" / "a" / "p.json", R"({"model": "../../../inputs/other.json"})");  // another file
  EXPECT_FALSE(CompareTrees(base / "ref", base / "deep" / "got").ok());
}

TEST(CompareTreesTest, MissingAndExtraFilesDiffer) {
  const fs::path dir = EditedCopy("files", "", "", "");
  fs::remove(dir / "energy.csv");
  Write(dir / "stale.csv", "t\n0\n");
  const TreeComparison c = CompareTrees(kCommitted, dir);
  EXPECT_EQ(c.differences, (std::vector<std::string>{"energy.csv: missing (the reference has it)",
                                                     "stale.csv: not in the reference"}));
  EXPECT_THROW(CompareTrees(kCommitted, dir / "nowhere"), InputError);
}

}  // namespace
}  // namespace koopctl::app
