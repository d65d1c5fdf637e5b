// Parsing a trajectory CSV (issue 19): the reader of 0.3.x (8b77ef3, kept here verbatim as
// LegacyParseCsv: std::getline over an istringstream, a vector of cells per line, push_back per
// value) against today's ReadCsv, on the same 400k-row file, paired in one program; and the
// trajectory reader behind identify (ReadTrajectories: episodes, the timestamp grid check).
//
//   build/parse_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "koopctl/core/csv.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/core/input_file.hpp"
#include "koopctl/io/trajectory.hpp"

namespace {

using koopctl::CsvTable;

// --- the 8b77ef3 reader, verbatim but for its names ---------------------------------------------

std::vector<std::string_view> LegacySplit(std::string_view line) {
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

std::string_view LegacyTrim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

CsvTable LegacyParseCsvStream(std::istream& in, std::string source) {
  using koopctl::Echo;
  CsvTable table;
  table.source = std::move(source);
  std::string line;
  long line_no = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (line_no == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
    const std::string_view view = LegacyTrim(line);
    if (!have_header) {
      if (view.empty() || view.front() == '#') continue;
      std::set<std::string> seen;
      for (auto cell : LegacySplit(view)) {
        const std::string name(LegacyTrim(cell));
        KOOPCTL_THROW_UNLESS(!name.empty(), table.source << ": line " << line_no
                                                         << ": empty column name in the header");
        KOOPCTL_THROW_UNLESS(seen.insert(name).second, table.source << ": line " << line_no
                                                                    << ": duplicate column \""
                                                                    << Echo(name) << "\"");
        table.header.push_back(name);
      }
      table.columns.resize(table.header.size());
      have_header = true;
      continue;
    }
    if (view.empty()) continue;
    const auto cells = LegacySplit(view);
    KOOPCTL_THROW_UNLESS(cells.size() == table.header.size(),
                         table.source << ": line " << line_no << ": expected "
                                      << table.header.size() << " cells like the header, got "
                                      << cells.size());
    for (size_t c = 0; c < cells.size(); ++c) {
      const std::string_view cell = LegacyTrim(cells[c]);
      double v = 0;
      const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
      KOOPCTL_THROW_UNLESS(ec == std::errc() && ptr == cell.data() + cell.size() && std::isfinite(v),
                           table.source << ": line " << line_no << ", column " << table.header[c]
                                        << ": expected a finite number, got \"" << Echo(cell) << "\"");
      table.columns[c].push_back(v);
    }
    table.lines.push_back(line_no);
  }
  KOOPCTL_THROW_UNLESS(have_header, table.source << ": no header row");
  KOOPCTL_THROW_UNLESS(table.rows() > 0, table.source << ": no data rows after the header");
  return table;
}

CsvTable LegacyReadCsv(const std::filesystem::path& path) {
  std::istringstream in(koopctl::ReadInputFile(path));
  return LegacyParseCsvStream(in, path.string());
}

// --- the file ------------------------------------------------------------------------------------

constexpr long kRows = 400000;

// 400k rows as `koopctl collect` writes them (shortest round-trip decimals), 100 episodes of
// 4000 samples at 1 kHz, t restarting at 0; values of a smooth motion plus noise (seed 19).
const std::filesystem::path& File() {
  static const std::filesystem::path path = [] {
    const auto p = std::filesystem::temp_directory_path() / "koopctl_parse_bench_400k.csv";
    std::mt19937_64 rng(19);
    std::normal_distribution<double> noise(0, 1e-3);
    std::string text = "t,q1,q2,dq1,dq2,tau1,tau2,episode\n";
    for (long r = 0; r < kRows; ++r) {
      const long k = r % 4000, e = r / 4000;
      const double t = 0.001 * static_cast<double>(k);
      const double v[] = {t, std::sin(t + e) + noise(rng), std::cos(0.7 * t) + noise(rng), std::cos(t + e) + noise(rng),
                          -0.7 * std::sin(0.7 * t) + noise(rng), 20 * std::sin(3 * t) + noise(rng),
                          -10 * std::cos(2 * t) + noise(rng), static_cast<double>(e)};
      for (size_t c = 0; c < std::size(v); ++c) text += (c ? "," : "") + koopctl::FormatDouble(v[c]);
      text += '\n';
    }
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }();
  return path;
}

// CPU time of the whole process (every thread) per iteration, beside the main thread's.
double ProcessCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

void Report(benchmark::State& state, const CsvTable& table) {
  const double bytes = static_cast<double>(std::filesystem::file_size(File()));
  state.counters["rows"] = static_cast<double>(table.rows());
  state.counters["MB/s"] = benchmark::Counter(bytes / 1e6, benchmark::Counter::kIsIterationInvariantRate);
}

// Both readers read the file (from the page cache) and build the same table.
void BM_ReadCsvLegacy(benchmark::State& state) {
  CsvTable table;
  File();
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) benchmark::DoNotOptimize(table = LegacyReadCsv(File()));
  state.counters["process_cpu_ms"] = 1e3 * (ProcessCpuSeconds() - cpu0) / static_cast<double>(state.iterations());
  Report(state, table);
}
BENCHMARK(BM_ReadCsvLegacy)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReadCsv(benchmark::State& state) {
  CsvTable table;
  File();
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) benchmark::DoNotOptimize(table = koopctl::ReadCsv(File()));
  state.counters["process_cpu_ms"] = 1e3 * (ProcessCpuSeconds() - cpu0) / static_cast<double>(state.iterations());
  // The same table, value for value: a benchmark of a reader that reads wrong is no benchmark.
  const CsvTable legacy = LegacyReadCsv(File());
  if (table.columns != legacy.columns || table.lines != legacy.lines || table.header != legacy.header) {
    state.SkipWithError("ReadCsv and the legacy reader disagree");
  }
  Report(state, table);
}
BENCHMARK(BM_ReadCsv)->Unit(benchmark::kMillisecond)->UseRealTime();

// identify's whole read phase: the file, the episodes, the timestamp check (ReadTrajectories).
void BM_ReadTrajectories(benchmark::State& state) {
  File();
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    auto data = koopctl::io::ReadTrajectories({File()}, {"q1", "q2", "dq1", "dq2"}, {"tau1", "tau2"});
    benchmark::DoNotOptimize(data);
  }
  state.counters["process_cpu_ms"] = 1e3 * (ProcessCpuSeconds() - cpu0) / static_cast<double>(state.iterations());
  state.counters["MB/s"] = benchmark::Counter(static_cast<double>(std::filesystem::file_size(File())) / 1e6,
                                              benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ReadTrajectories)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
