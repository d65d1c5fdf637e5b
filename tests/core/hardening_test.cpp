// Issue 22 at the core: bounded messages, exact integers and seeds, and only regular files read.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "koopctl/core/config.hpp"
#include "koopctl/core/csv.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/core/input_file.hpp"

namespace koopctl {
namespace {
namespace fs = std::filesystem;

std::string InputErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

fs::path Scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("koopctl_core_hardening_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(EchoTest, CutsLongInputWithItsLengthAndEscapesControlCharacters) {
  EXPECT_EQ(Echo("short"), "short");
  EXPECT_EQ(Echo("a\nb\x01"), "a\\nb\\x01");
  const std::string echoed = Echo(std::string(50000, 'k'));
  EXPECT_EQ(echoed, std::string(kMaxEcho, 'k') + "… (50000 characters)");
  // A cut never splits a UTF-8 sequence: "é" is two bytes.
  std::string accents;
  for (int i = 0; i < 100; ++i) accents += "é";
  const std::string cut = Echo(accents, 5);
  EXPECT_EQ(cut.substr(0, 4), "éé");
  EXPECT_EQ(cut.substr(4, 3), "…");
}

TEST(EchoTest, EveryInputErrorIsOneBoundedLine) {
  const std::string what = InputErrorOf([] { KOOPCTL_THROW("f.json: key: " << std::string(100000, 'x') << "\nsecond line: expected y"); });
  EXPECT_LE(what.size(), 400u);
  EXPECT_EQ(what.find('\n'), std::string::npos);
  EXPECT_NE(what.find("f.json: key: xxx"), std::string::npos) << what;  // the head names the file and key
  EXPECT_NE(what.find("expected y"), std::string::npos) << what;        // the tail says what was expected
  EXPECT_NE(what.find("characters)"), std::string::npos) << what;
}

TEST(EchoTest, NoSuggestionSearchOnLongStrings) {
  const std::string key(50000, 'm');
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(NearestWord(key, {"m1", "m2", "mmmmmmm"}), "");
  const Json j = Json::parse("{\"" + key + "\": 1}");
  ConfigNode node(j, "p.json", "plant");
  const std::string what = InputErrorOf([&] { node.Finish(); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 0.5);  // quadratic on 50k characters took seconds; linear takes microseconds
  EXPECT_NE(what.find("p.json: plant.mmmm"), std::string::npos) << what;
  EXPECT_NE(what.find("(50000 characters): unknown key"), std::string::npos) << what;
  EXPECT_LE(what.size(), 400u);
}

TEST(IntegerTest, ReadsSixtyFourBitsExactlyAndRefusesWhatDoesNotFit) {
  const Json j = Json::parse(R"({"max": 18446744073709551615, "over": 18446744073709551616, "neg": -1,
                                 "min": -9223372036854775808, "big": 1e10, "frac": 2.5, "whole": 3.0})");
  ConfigNode node(j, "f.json", "c");
  EXPECT_EQ(node.IntegerOf<std::uint64_t>("max", std::nullopt, Range::Seed()), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(node.IntegerOf<int>("whole", std::nullopt), 3);
  EXPECT_EQ(InputErrorOf([&] { node.IntegerOf<std::uint64_t>("over", std::nullopt, Range::Seed()); }),
            "koopctl: f.json: c.over: expected an integer >= 0 and <= 18446744073709551615, got 1.8446744073709552e+19");
  EXPECT_EQ(InputErrorOf([&] { node.IntegerOf<std::uint64_t>("neg", std::nullopt, Range::Seed()); }),
            "koopctl: f.json: c.neg: expected an integer >= 0 and <= 18446744073709551615, got -1");
  EXPECT_EQ(InputErrorOf([&] { node.IntegerOf<std::uint64_t>("min", std::nullopt); }),
            "koopctl: f.json: c.min: expected an integer >= 0, got -9223372036854775808");
  EXPECT_EQ(InputErrorOf([&] { node.IntegerOf<int>("big", std::nullopt, Range::Positive()); }),
            "koopctl: f.json: c.big: expected an integer >= 1 and <= 2147483647, got 10000000000.0");
  EXPECT_EQ(InputErrorOf([&] { node.IntegerOf<long>("frac", std::nullopt); }),
            "koopctl: f.json: c.frac: expected an integer, got 2.5");
}

TEST(IntegerTest, SeedsOnTheCommandLineAreIntegersBelowTwoToTheSixtyFour) {
  EXPECT_EQ(ParseSeed("0", "--seed"), 0u);
  EXPECT_EQ(ParseSeed("18446744073709551615", "--seed"), std::numeric_limits<std::uint64_t>::max());
  for (const char* bad : {"-1", "18446744073709551616", "1e3", "", "+1", "12abc"}) {
    EXPECT_NE(InputErrorOf([&] { ParseSeed(bad, "--seed"); }).find("--seed: expected an integer >= 0 and < 2^64"),
              std::string::npos)
        << bad;
  }
}

TEST(InputFileTest, OnlyRegularFilesAreRead) {
  const fs::path dir = Scratch("special");
  EXPECT_EQ(InputErrorOf([&] { ReadInputFile(dir); }), "koopctl: " + dir.string() + ": is a directory; expected a regular file");
  const fs::path fifo = dir / "pipe.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Returns at once: the open does not wait for a writer.
  EXPECT_EQ(InputErrorOf([&] { ReadCsv(fifo); }), "koopctl: " + fifo.string() + ": is a FIFO (named pipe); expected a regular file");
  EXPECT_EQ(InputErrorOf([&] { ReadJsonFile("/dev/zero"); }), "koopctl: /dev/zero: is a character device; expected a regular file");
  EXPECT_NE(InputErrorOf([&] { ReadJsonFile(dir / "none.json"); }).find("none.json: cannot open the file"), std::string::npos);
  std::ofstream(dir / "ok.json") << R"({"a": 1})";
  fs::create_symlink(dir / "ok.json", dir / "link.json");
  EXPECT_EQ(ReadJsonFile(dir / "link.json")["a"], 1);  // a link to a regular file is one
  fs::remove_all(dir);
}

TEST(InputFileTest, ACsvWithAByteOrderMarkReadsAsWithout) {
  const fs::path dir = Scratch("bom");
  std::ofstream(dir / "bom.csv") << "\xEF\xBB\xBFt,q1\n0,1\n1,2\n";
  const CsvTable table = ReadCsv(dir / "bom.csv");
  EXPECT_EQ(table.header, (std::vector<std::string>{"t", "q1"}));
  EXPECT_EQ(table.columns[table.Column("t")], (std::vector<double>{0, 1}));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace koopctl
