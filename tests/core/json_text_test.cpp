// ParseJson / ReadJsonFile: nesting refused before parsing, numbers that overflow a double
// reported with the line and column, syntax errors with nlohmann's position.

#include <gtest/gtest.h>

#include <string>

#include "koopctl/core/error.hpp"
#include "koopctl/core/json_text.hpp"

namespace koopctl {
namespace {

std::string Message(const std::string& text) {
  try {
    ParseJson(text, "in.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string Nested(int depth, const std::string& inner = "1") {
  return std::string(depth, '[') + inner + std::string(depth, ']');
}

TEST(ParseJsonTest, AcceptsTheDeepestAllowedNesting) {
  const Json j = ParseJson(Nested(kMaxJsonDepth), "in.json");
  const Json* node = &j;
  for (int i = 0; i < kMaxJsonDepth; ++i) node = &(*node)[0];
  EXPECT_EQ(*node, 1);
}

TEST(ParseJsonTest, RefusesDeeperNestingWithItsPosition) {
  // Line 2: the first bracket past the limit is the 65th, at column 65.
  std::string text = "\n";
  text += Nested(kMaxJsonDepth + 1);
  const std::string m = Message(text);
  EXPECT_NE(m.find("in.json: line 2, column " + std::to_string(kMaxJsonDepth + 1) + ": JSON nested deeper than"),
            std::string::npos)
      << m;
}

TEST(ParseJsonTest, RefusesAMillionLevelsWithoutCrashing) {
  EXPECT_NE(Message(std::string(1000000, '[')).find("nested deeper than"), std::string::npos);
  EXPECT_NE(Message(Nested(200000, "{\"a\": 1}")).find("nested deeper than"), std::string::npos);
}

TEST(ParseJsonTest, BracketsInsideStringsDoNotCount) {
  const std::string brackets(1000, '[');
  const Json j = ParseJson("{\"text\": \"" + brackets + "\\\"" + brackets + "\"}", "in.json");
  EXPECT_EQ(j["text"].get<std::string>().size(), 2001u);
}

TEST(ParseJsonTest, ReportsAnOverflowingNumberWithItsLineAndColumn) {
  // 1e400 starts at column 9 of line 2.
  const std::string m = Message("{\n  \"m1\": 1e400\n}");
  EXPECT_NE(m.find("in.json: line 2, column 9: number 1e400 overflows a double"), std::string::npos) << m;
  EXPECT_NE(Message("[-2.5e999]").find("line 1, column 2: number -2.5e999 overflows"), std::string::npos);
}

TEST(ParseJsonTest, KeepsTheLargestFiniteDoubleAndUnderflowsToZero) {
  EXPECT_EQ(ParseJson("1.7976931348623157e308", "in.json").get<double>(), 1.7976931348623157e308);
  // An underflow loses nothing a double could hold; it is not an error.
  EXPECT_EQ(ParseJson("1e-400", "in.json").get<double>(), 0.0);
}

TEST(ParseJsonTest, SyntaxErrorsNameTheSourceAndPosition) {
  const std::string m = Message("{\"a\": tru}");
  EXPECT_NE(m.find("in.json: malformed JSON: parse error at line 1, column"), std::string::npos) << m;
  EXPECT_NE(Message("{\"a\": 1} extra").find("in.json: malformed JSON"), std::string::npos);
  EXPECT_NE(Message("").find("in.json: malformed JSON"), std::string::npos);
}

TEST(ParseJsonTest, KeepsKeyOrder) {
  const Json j = ParseJson("{\"z\": 1, \"a\": 2}", "in.json");
  EXPECT_EQ(j.begin().key(), "z");
}

}  // namespace
}  // namespace koopctl
