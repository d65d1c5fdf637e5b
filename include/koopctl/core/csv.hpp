#pragma once
// Reading numeric CSV tables: `#` comment lines (and blank lines) allowed before the header, a
// header row of unique column names, then rows of finite numbers, comma-separated. Every error
// names the file, the line and the column ("data.csv: line 12, column dq1: expected a finite
// number, got \"abc\"").

#include <filesystem>
#include <string>
#include <vector>

namespace koopctl {

struct CsvTable {
  std::string source;                        ///< the file, for messages
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;  ///< columns[c][r]
  std::vector<long> lines;                   ///< file line of each row (1-based)

  long rows() const { return lines.empty() ? 0 : static_cast<long>(lines.size()); }
  /// Index of the named column; throws InputError naming the file and the column.
  int Column(const std::string& name) const;
  bool HasColumn(const std::string& name) const;
};

/// Throws InputError on a missing file, an empty table, duplicate or empty column names, ragged
/// rows, or cells that are not finite numbers.
CsvTable ReadCsv(const std::filesystem::path& path);
/// As ReadCsv, on CSV text already in memory; `source` names it in messages.
CsvTable ParseCsv(const std::string& text, std::string source);

/// The shortest decimal that reads back as the same double (deterministic output bytes).
std::string FormatDouble(double v);

}  // namespace koopctl
