// The CSV reader on files of many chunks (it parses about 1 MB per chunk, in parallel): the same
// table as an independent reading of the same text, line numbers right across chunk ends, and the
// first error in file order whatever chunk holds it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "koopctl/core/csv.hpp"
#include "koopctl/core/error.hpp"

namespace koopctl::csv_reader_test {

// A text of `rows` rows of 5 columns; every 997th line is blank, lines end in CRLF every 3rd row,
// cells have spaces around them every 5th row. Also returns the values and each row's file line,
// counted here independently of the reader.
struct Text {
  std::string csv;
  std::vector<std::vector<double>> columns;
  std::vector<long> lines;
};

Text MakeText(long rows) {
  Text out;
  out.csv = "# a comment before the header\n\nt,a,b,c,d\n";
  long line = 3;
  out.columns.resize(5);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  for (long r = 0; r < rows; ++r) {
    if (r % 997 == 0) out.csv += "  \n", ++line;
    ++line;
    for (int c = 0; c < 5; ++c) {
      const double v = c == 0 ? 0.001 * static_cast<double>(r) : u(rng) * std::pow(10.0, static_cast<int>(r % 7) - 3);
      out.columns[c].push_back(v);
      if (c) out.csv += ',';
      out.csv += r % 5 == 0 ? " \t" + FormatDouble(v) + " " : FormatDouble(v);
    }
    out.csv += r % 3 == 0 ? "\r\n" : "\n";
    out.lines.push_back(line);
  }
  return out;
}

std::string ErrorOf(const std::string& csv) {
  try {
    ParseCsv(csv, "big.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

// The byte offset of the start of file line `line` (1-based).
size_t LineStart(const std::string& csv, long line) {
  size_t pos = 0;
  for (long l = 1; l < line; ++l) pos = csv.find('\n', pos) + 1;
  return pos;
}

// About 2.7 MB: three chunks.
const Text& BigText() {
  static const Text text = MakeText(60000);
  return text;
}

TEST(CsvReader, ManyChunksGiveTheValuesAndLinesOfTheText) {
  const Text& text = BigText();
  ASSERT_GT(text.csv.size(), size_t{5} << 19);
  const CsvTable table = ParseCsv(text.csv, "big.csv");
  EXPECT_EQ(table.header, (std::vector<std::string>{"t", "a", "b", "c", "d"}));
  EXPECT_EQ(table.lines, text.lines);
  ASSERT_EQ(table.columns.size(), 5u);
  for (int c = 0; c < 5; ++c) EXPECT_EQ(table.columns[c], text.columns[c]) << c;  // shortest decimals read back exactly
}

TEST(CsvReader, TheFirstErrorInFileOrderIsReportedWhicheverChunkHoldsIt) {
  const Text& text = BigText();
  const long early = text.lines[20001], late = text.lines[55000];
  std::string csv = text.csv;
  // The later error first (offsets stay valid for the earlier line).
  csv.insert(LineStart(csv, late), "1,2,3\n");  // a ragged row becomes line `late`
  csv.replace(LineStart(csv, early), 1, "x");   // the first cell of line `early` is no number
  const std::string e = ErrorOf(csv);
  EXPECT_NE(e.find("big.csv: line " + std::to_string(early) + ", column t: expected a finite number, got \"x"),
            std::string::npos)
      << e;
  // Alone, the later one is reported with its own line.
  csv = text.csv;
  csv.insert(LineStart(csv, late), "1,2,3\n");
  EXPECT_NE(ErrorOf(csv).find("big.csv: line " + std::to_string(late) + ": expected 5 cells like the header, got 3"),
            std::string::npos)
      << ErrorOf(csv);
}

TEST(CsvReader, ARowWithTooFewCellsIsReportedAsSuchEvenWhenACellIsAlsoBad) {
  EXPECT_NE(ErrorOf("a,b,c\n1,2,3\nx,2\n").find("line 3: expected 3 cells like the header, got 2"), std::string::npos);
  EXPECT_NE(ErrorOf("a,b,c\n1,2,3\n1,nan,3\n").find("line 3, column b: expected a finite number, got \"nan\""),
            std::string::npos);
  EXPECT_NE(ErrorOf("a,b\n1,2 3\n").find("line 2, column b: expected a finite number, got \"2 3\""), std::string::npos);
  EXPECT_NE(ErrorOf("a,b\n1,\r2\n").find("line 2, column b"), std::string::npos);  // a CR inside a cell is no space
  EXPECT_NE(ErrorOf("a,b\n1,1e999\n").find("line 2, column b"), std::string::npos);
  EXPECT_NE(ErrorOf("a,b\n\n\n").find("no data rows after the header"), std::string::npos);
}

TEST(CsvReader, LastLineWithoutNewlineAndByteOrderMark) {
  const CsvTable table = ParseCsv("\xEF\xBB\xBFt,x\n0,1\n\n1,2", "bom.csv");
  EXPECT_EQ(table.header, (std::vector<std::string>{"t", "x"}));
  EXPECT_EQ(table.lines, (std::vector<long>{2, 4}));
  EXPECT_EQ(table.columns[1], (std::vector<double>{1, 2}));
}

}  // namespace koopctl::csv_reader_test
