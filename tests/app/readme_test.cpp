// README.md repeats tables that `koopctl reproduce` writes into results/paper/claims.md; they must
// agree. Each repeated block is fenced by <!-- begin:NAME --> and <!-- end:NAME --> in both files;
// regenerate results/paper and copy the block when a number changes.

#include <gtest/gtest.h>

#include <string>

#include "cli_helpers.hpp"

namespace koopctl {
namespace {

std::string Block(const std::string& text, const std::string& name) {
  const std::string begin = "<!-- begin:" + name + " -->", end = "<!-- end:" + name + " -->";
  const size_t a = text.find(begin), b = text.find(end);
  if (a == std::string::npos || b == std::string::npos || b < a) return "(no block " + name + ")";
  return text.substr(a + begin.size(), b - a - begin.size());
}

TEST(ReadmeTest, TablesAgreeWithTheCommittedReproduction) {
  const std::string readme = testing::ReadText(testing::SourcePath("README.md"));
  const std::string claims = testing::ReadText(testing::SourcePath("results/paper/claims.md"));
  int blocks = 0;
  for (const char* name : {"claims", "runs", "laws", "boundary", "identification", "mismatch"}) {
    if (readme.find(std::string("<!-- begin:") + name + " -->") == std::string::npos) continue;
    ++blocks;
    EXPECT_EQ(Block(readme, name), Block(claims, name)) << "README.md block " << name;
  }
  EXPECT_GE(blocks, 3) << "README.md repeats at least the runs, claims and identification tables";
}

}  // namespace
}  // namespace koopctl
