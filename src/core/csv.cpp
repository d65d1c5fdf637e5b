#include "koopctl/core/csv.hpp"

#include <sys/mman.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <exception>
#include <optional>
#include <set>

#include "koopctl/core/config.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/core/input_file.hpp"

namespace koopctl {
namespace {

std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> cells;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    cells.push_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

}  // namespace

int CsvTable::Column(const std::string& name) const {
  for (size_t c = 0; c < header.size(); ++c) {
    if (header[c] == name) return static_cast<int>(c);
  }
  const std::string near = NearestWord(name, header);
  KOOPCTL_THROW(source << ": missing column \"" << Echo(name) << "\""
                       << (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
}

bool CsvTable::HasColumn(const std::string& name) const {
  for (const auto& h : header) {
    if (h == name) return true;
  }
  return false;
}

namespace {

// The parser reads the text in place: lines are views into it, cells are parsed where they stand
// (std::from_chars, no per-cell allocation), and the body is cut at line ends into chunks of about
// kChunkBytes parsed in parallel. The chunks depend on the text only, and a chunk's rows land at
// their place in file order, so the table is the same for any thread count; the first error in
// file order is the one thrown.
constexpr size_t kChunkBytes = size_t{1} << 20;

// A line's end (its '\n', or the end of the text).
size_t LineEnd(std::string_view text, size_t from) {
  const void* nl = from < text.size() ? std::memchr(text.data() + from, '\n', text.size() - from) : nullptr;
  return nl ? static_cast<size_t>(static_cast<const char*>(nl) - text.data()) : text.size();
}

class Body {
 public:
  Body(CsvTable* table, std::string_view text) : table_(*table), text_(text) {
    for (auto& column : table->columns) columns_.push_back(column.data());
  }

  // Parses the line that starts at `pos` into row `row` of the columns, unless it is blank
  // (only ' ', '\t', '\r'); returns whether it held a row, and sets `next` to the next line's
  // start. The fast path accepts only what the checks below accept and gives the same doubles;
  // anything else (a blank line too) takes the checks.
  bool Line(size_t pos, long line_no, size_t row, size_t* next) const {
    const char* p = text_.data() + pos;
    const char* const end = text_.data() + text_.size();
    const size_t n = columns_.size();
    for (size_t c = 0; c < n; ++c) {
      while (p < end && (*p == ' ' || *p == '\t')) ++p;
      double v = 0;
      const auto [ptr, ec] = std::from_chars(p, end, v);
      if (ec != std::errc() || !std::isfinite(v)) return Checked(pos, line_no, row, next);
      columns_[c][row] = v;
      p = ptr;
      while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
      if (c + 1 < n) {
        if (p == end || *p != ',') return Checked(pos, line_no, row, next);
        ++p;
      }
    }
    if (p != end && *p != '\n') return Checked(pos, line_no, row, next);
    *next = static_cast<size_t>(p - text_.data()) + 1;
    return true;
  }

 private:
  // The line as the reader has always read it: trimmed, blank or a row; of a row, the cell count
  // is checked first, then each cell in order.
  bool Checked(size_t pos, long line_no, size_t row, size_t* next) const {
    const size_t nl = LineEnd(text_, pos);
    *next = nl + 1;
    const std::string_view view = Trim(text_.substr(pos, nl - pos));
    if (view.empty()) return false;
    const auto cells = Split(view);
    KOOPCTL_THROW_UNLESS(cells.size() == table_.header.size(),
                         table_.source << ": line " << line_no << ": expected " << table_.header.size()
                                       << " cells like the header, got " << cells.size());
    for (size_t c = 0; c < cells.size(); ++c) {
      const std::string_view cell = Trim(cells[c]);
      double v = 0;
      const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
      KOOPCTL_THROW_UNLESS(ec == std::errc() && ptr == cell.data() + cell.size() && std::isfinite(v),
                           table_.source << ": line " << line_no << ", column " << table_.header[c]
                                         << ": expected a finite number, got \"" << Echo(cell) << "\"");
      columns_[c][row] = v;
    }
    return true;
  }

  const CsvTable& table_;
  std::string_view text_;
  std::vector<double*> columns_;
};

// One chunk of the body: [begin, end) of the text, whole lines.
struct Chunk {
  size_t begin = 0, end = 0;
  long lines = 0;        // newlines in it
  long first_line = 0;   // the file line of its first line
  size_t first_row = 0;  // where its rows go: one place per line before it (blank lines left out later)
  size_t rows = 0;       // rows parsed
  std::exception_ptr error;
};

// v.resize(n), on huge pages where the kernel has them on request: a 400k-row table is 26 MB,
// and faulting it in 4 KB pages costs more than parsing the numbers into it.
template <class T>
void Allocate(std::vector<T>* v, size_t n) {
  v->reserve(n);
  constexpr uintptr_t kHuge = uintptr_t{2} << 20;
  const auto begin = (reinterpret_cast<uintptr_t>(v->data()) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<uintptr_t>(v->data() + n)) & ~(kHuge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice only
  v->resize(n);
}

// A chunk's newlines; an unsigned count per 256-byte block, so that the loop vectorizes.
long Newlines(std::string_view text, const Chunk& chunk) {
  long total = 0;
  for (size_t block = chunk.begin; block < chunk.end; block += 256) {
    unsigned n = 0;
    const size_t end = std::min(chunk.end, block + 256);
    for (size_t i = block; i < end; ++i) n += text[i] == '\n';
    total += n;
  }
  return total;
}

void ParseChunk(const Body& body, long* lines, Chunk* chunk) {
  try {
    long line_no = chunk->first_line;
    size_t row = chunk->first_row;
    for (size_t pos = chunk->begin; pos < chunk->end; ++line_no) {
      if (body.Line(pos, line_no, row, &pos)) lines[row++] = line_no;
    }
    chunk->rows = row - chunk->first_row;
  } catch (...) {
    chunk->error = std::current_exception();
  }
}

// The header: the first line that is not blank or a `#` comment; none if the text has no such
// line. Sets `pos` to the next line's start and `line_no` to the header's line.
std::optional<CsvTable> ParseHeader(std::string_view text, std::string source, size_t* pos, long* line_no) {
  CsvTable table;
  table.source = std::move(source);
  bool have_header = false;
  while (!have_header && *pos < text.size()) {
    ++*line_no;
    const size_t nl = LineEnd(text, *pos);
    const std::string_view view = Trim(text.substr(*pos, nl - *pos));
    *pos = nl + 1;
    if (view.empty() || view.front() == '#') continue;
    std::set<std::string> seen;
    for (auto cell : Split(view)) {
      const std::string name(Trim(cell));
      KOOPCTL_THROW_UNLESS(!name.empty(), table.source << ": line " << *line_no
                                                       << ": empty column name in the header");
      KOOPCTL_THROW_UNLESS(seen.insert(name).second, table.source << ": line " << *line_no
                                                                  << ": duplicate column \""
                                                                  << Echo(name) << "\"");
      table.header.push_back(name);
    }
    have_header = true;
  }
  if (!have_header) return std::nullopt;
  return table;
}

// The rows of `text` (whole lines of the body) into a table named like `head`; `line_no` is the
// file line before the text, and is advanced past it. The text is cut at line ends into chunks of
// about kChunkBytes. A first pass counts each chunk's lines (in parallel), so that every chunk
// knows its first line's number and where its rows go; a second parses them.
CsvTable ParseRows(std::string_view text, const CsvTable& head, long* line_no) {
  std::vector<Chunk> chunks;
  for (size_t begin = 0; begin < text.size();) {
    const size_t end = begin + kChunkBytes >= text.size() ? text.size()
                                                          : std::min(text.size(), LineEnd(text, begin + kChunkBytes) + 1);
    Chunk chunk;
    chunk.begin = begin, chunk.end = end;
    chunks.push_back(chunk);
    begin = end;
  }
  tbb::parallel_for(size_t{0}, chunks.size(), [&](size_t i) { chunks[i].lines = Newlines(text, chunks[i]); });
  size_t places = 0;
  for (auto& chunk : chunks) {
    chunk.first_line = *line_no + 1, chunk.first_row = places;
    *line_no += chunk.lines, places += static_cast<size_t>(chunk.lines);
  }
  places += chunks.empty() || text.back() == '\n' ? 0 : 1;  // a last line without a newline
  CsvTable table;
  table.source = head.source, table.header = head.header;
  table.columns.resize(table.header.size());
  for (auto& column : table.columns) Allocate(&column, places);
  Allocate(&table.lines, places);
  const Body body(&table, text);
  tbb::parallel_for(size_t{0}, chunks.size(), [&](size_t i) { ParseChunk(body, table.lines.data(), &chunks[i]); });
  for (const auto& chunk : chunks) {
    if (chunk.error) std::rethrow_exception(chunk.error);
  }
  // Blank lines took no row: close the gaps they left, in file order (rows only move down).
  size_t rows = 0;
  for (const auto& chunk : chunks) {
    if (chunk.first_row != rows) {
      for (auto& column : table.columns) {
        std::copy_n(column.begin() + static_cast<long>(chunk.first_row), chunk.rows, column.begin() + static_cast<long>(rows));
      }
      std::copy_n(table.lines.begin() + static_cast<long>(chunk.first_row), chunk.rows,
                  table.lines.begin() + static_cast<long>(rows));
    }
    rows += chunk.rows;
  }
  for (auto& column : table.columns) column.resize(rows);
  table.lines.resize(rows);
  return table;
}

// A UTF-8 byte-order mark (spreadsheet exports write one) is not part of the first name.
std::string_view WithoutBom(std::string_view text) { return text.substr(0, 3) == "\xEF\xBB\xBF" ? text.substr(3) : text; }

CsvTable ParseCsvText(std::string_view text, std::string source) {
  text = WithoutBom(text);
  long line_no = 0;
  size_t pos = 0;
  const std::optional<CsvTable> head = ParseHeader(text, source, &pos, &line_no);
  KOOPCTL_THROW_UNLESS(head, source << ": no header row");
  CsvTable table = ParseRows(text.substr(std::min(pos, text.size())), *head, &line_no);
  KOOPCTL_THROW_UNLESS(table.rows() > 0, table.source << ": no data rows after the header");
  return table;
}

}  // namespace

CsvTable ReadCsv(const std::filesystem::path& path) {
  const InputFileMap file(path);
  return ParseCsvText(file.text(), path.string());
}

void ReadCsvWindows(const std::filesystem::path& path, size_t window_bytes, const std::function<void(CsvTable&)>& each) {
  if (InputFileSize(path) <= window_bytes) {
    CsvTable table = ReadCsv(path);
    each(table);
    return;
  }
  // Read, not mapped: the process holds one window of text, whatever the file's size. Each
  // window is cut after its last whole line; the rest starts the next one.
  InputFileStream in(path);
  std::string text;
  std::optional<CsvTable> head;
  long line_no = 0, rows = 0;
  for (bool end = false; !end;) {
    end = in.ReadMore(&text, window_bytes) == 0;
    const size_t cut = end ? text.size() : text.rfind('\n') + 1;  // npos + 1 == 0: a line longer than a window
    if (cut == 0 && !end) continue;
    std::string_view piece(text.data(), cut);
    if (!head) {  // the header is looked for in the whole lines read so far
      piece = WithoutBom(piece);
      size_t pos = 0;
      line_no = 0;
      head = ParseHeader(piece, path.string(), &pos, &line_no);
      KOOPCTL_THROW_UNLESS(head || !end, path.string() << ": no header row");
      if (!head) continue;
      piece.remove_prefix(std::min(pos, piece.size()));
    }
    CsvTable table = ParseRows(piece, *head, &line_no);
    rows += table.rows();
    if (table.rows() > 0) each(table);
    text.erase(0, cut);
  }
  KOOPCTL_THROW_UNLESS(rows > 0, path.string() << ": no data rows after the header");
}

CsvTable ParseCsv(const std::string& text, std::string source) { return ParseCsvText(text, std::move(source)); }

std::string FormatDouble(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

}  // namespace koopctl
