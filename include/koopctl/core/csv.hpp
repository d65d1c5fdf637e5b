#pragma once
// Reading numeric CSV tables: `#` comment lines (and blank lines) allowed before the header, a
// header row of unique column names, then rows of finite numbers, comma-separated. Every error
// names the file, the line and the column ("data.csv: line 12, column dq1: expected a finite
// number, got \"abc\"").

#include <filesystem>
#include <functional>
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
/// Reads a CSV file as ReadCsv does, in windows of consecutive rows: `each` gets, in file order,
/// each window's table (header, source and file lines as ReadCsv gives them; windows without rows
/// are skipped), parsed from about `window_bytes` of the text. A file of at most `window_bytes` is
/// one window. A large file's text is handed back to the system as it is parsed
/// (core/input_file.hpp), so reading it costs one window, not the file. The checks and messages are
/// ReadCsv's, the first error in file order; an empty table is refused once the file is read.
void ReadCsvWindows(const std::filesystem::path& path, size_t window_bytes,
                    const std::function<void(CsvTable&)>& each);
/// As ReadCsv, on CSV text already in memory; `source` names it in messages.
CsvTable ParseCsv(const std::string& text, std::string source);

/// The shortest decimal that reads back as the same double (deterministic output bytes).
std::string FormatDouble(double v);

}  // namespace koopctl
