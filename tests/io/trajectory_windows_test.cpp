// Large files read in windows of text (core/csv.hpp ReadCsvWindows, io/trajectory.hpp
// ReadTrajectories): whatever the window, the rows, file lines, episodes and messages are those of
// the file read whole.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "koopctl/core/csv.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/io/trajectory.hpp"

namespace koopctl::io::trajectory_windows_test {

namespace fs = std::filesystem;

// A folder of this test's own: ctest runs each test as its own process, several at once.
fs::path WriteTemp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(::testing::TempDir()) /
                       ("koopctl_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                        "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << text;
  return dir / name;
}

// Three episodes of a linear plant (the middle one long), stamps at 2 ms restarting per episode;
// a byte-order mark, a comment and a blank line before the header, blank lines and CRLF endings in
// the body, and no newline after the last row.
std::string EpisodesCsv() {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::string csv = "\xEF\xBB\xBF# log\n\nepisode,t,x1,x2,u1\n";
  for (int e = 0; e < 3; ++e) {
    double x1 = 0.1 * e, x2 = -0.2;
    const int n = e == 1 ? 3000 : 400;
    for (int k = 0; k < n; ++k) {
      const double uk = u(rng);
      if (k % 701 == 5) csv += "\n";
      csv += std::to_string(e) + "," + FormatDouble(0.002 * k) + "," + FormatDouble(x1) + "," + FormatDouble(x2) + "," +
             FormatDouble(uk) + (k % 3 == 0 ? "\r\n" : "\n");
      const double next = 0.99 * x1 + 0.05 * x2;
      x2 = -0.04 * x1 + 0.98 * x2 + 0.02 * uk, x1 = next + 0.01 * uk;
    }
  }
  csv.pop_back();
  return csv;
}

CsvTable Concatenated(const fs::path& file, size_t window, int* windows) {
  CsvTable all;
  *windows = 0;
  ReadCsvWindows(file, window, [&](CsvTable& t) {
    ++*windows;
    EXPECT_GT(t.rows(), 0);
    if (all.header.empty()) all.header = t.header, all.source = t.source, all.columns.resize(t.columns.size());
    EXPECT_EQ(t.header, all.header);
    for (size_t c = 0; c < t.columns.size(); ++c) all.columns[c].insert(all.columns[c].end(), t.columns[c].begin(), t.columns[c].end());
    all.lines.insert(all.lines.end(), t.lines.begin(), t.lines.end());
  });
  return all;
}

template <class F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(ReadWindows, AnyWindowGivesTheRowsAndLinesOfTheWholeFile) {
  const fs::path file = WriteTemp("episodes.csv", EpisodesCsv());
  const CsvTable whole = ReadCsv(file);
  ASSERT_EQ(whole.rows(), 3800);
  // Smaller than a line, a few lines, many lines, the whole file.
  for (const size_t window : {size_t{7}, size_t{300}, size_t{20000}, size_t{1} << 30}) {
    int windows = 0;
    const CsvTable read = Concatenated(file, window, &windows);
    EXPECT_EQ(windows > 1, window < fs::file_size(file)) << window;
    EXPECT_EQ(read.header, whole.header) << window;
    EXPECT_EQ(read.lines, whole.lines) << window;
    EXPECT_EQ(read.columns, whole.columns) << window;
  }
}

TEST(ReadWindows, ErrorsNameTheSameLineAsTheWholeFile) {
  std::string csv = EpisodesCsv();
  const size_t at = csv.find("\n2,") + 1;  // the first row of the last episode
  csv.replace(at, 1, "z");
  const fs::path file = WriteTemp("bad.csv", csv);
  const std::string whole = ErrorOf([&] { ReadCsv(file); });
  ASSERT_NE(whole.find(", column episode: expected a finite number, got \"z\""), std::string::npos) << whole;
  EXPECT_EQ(ErrorOf([&] { ReadCsvWindows(file, 500, [](CsvTable&) {}); }), whole);
  const fs::path empty = WriteTemp("empty.csv", "t,x\n" + std::string(4000, '\n'));
  EXPECT_EQ(ErrorOf([&] { ReadCsvWindows(empty, 100, [](CsvTable&) {}); }), ErrorOf([&] { ReadCsv(empty); }));
}

TEST(ReadWindows, TrajectoriesReadInWindowsEqualTheWholeRead) {
  const fs::path file = WriteTemp("episodes.csv", EpisodesCsv());
  const auto whole = ReadTrajectories({file}, {"x1", "x2"}, {"u1"});
  const auto windowed = ReadTrajectories({file}, {"x1", "x2"}, {"u1"}, {}, 1000);
  ASSERT_EQ(whole.states.size(), 3u);
  ASSERT_EQ(windowed.states.size(), 3u);
  for (size_t e = 0; e < 3; ++e) {
    EXPECT_EQ(windowed.states[e], whole.states[e]) << e;
    EXPECT_EQ(windowed.inputs[e], whole.inputs[e]) << e;
  }
  EXPECT_EQ(whole.states[1].rows(), 3000);
  EXPECT_EQ(windowed.dt, whole.dt);
  EXPECT_EQ(windowed.time, whole.time);
}

TEST(ReadWindows, AStampThatDoesNotIncreaseIsNamedAsInTheWholeRead) {
  std::string csv = EpisodesCsv();
  const size_t at = csv.find("\n1,0.004,") + 1;  // episode 1, k = 2: its stamp goes back to 0
  csv.replace(at, 8, "1,0,");
  const fs::path file = WriteTemp("back.csv", csv);
  const std::string whole = ErrorOf([&] { ReadTrajectories({file}, {"x1", "x2"}, {"u1"}); });
  ASSERT_NE(whole.find("column t: time 0 does not increase (previous 0.002)"), std::string::npos) << whole;
  EXPECT_EQ(ErrorOf([&] { ReadTrajectories({file}, {"x1", "x2"}, {"u1"}, {}, 600); }), whole);
}

}  // namespace koopctl::io::trajectory_windows_test
