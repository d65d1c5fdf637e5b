#include "koopctl/io/trajectory.hpp"

#include "koopctl/core/config.hpp"
#include "koopctl/core/csv.hpp"
#include "koopctl/io/data_table.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/core/joint_names.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <exception>
#include <cmath>

namespace koopctl::io {

TrajectoryRecorder::TrajectoryRecorder(int joints, std::vector<std::string> signal_names, long stride)
    : joints_(joints), signal_names_(std::move(signal_names)), stride_(stride) {
  KOOPCTL_DEMAND(stride_ >= 1);
}

void TrajectoryRecorder::Add(const sim::Sample& s) {
  if (seen_++ % stride_ != 0) return;
  body_ += FormatDouble(s.t);
  for (const JointVec* v : {&s.q, &s.dq, &s.tau, &s.ref.q}) {
    for (Eigen::Index i = 0; i < v->size(); ++i) {
      body_ += ',';
      body_ += FormatDouble((*v)[i]);
    }
  }
  for (double v : s.signals) {
    body_ += ',';
    body_ += FormatDouble(v);
  }
  body_ += '\n';
  ++rows_;
}

sim::Observer TrajectoryRecorder::AsObserver() {
  return [this](const sim::Sample& s) { Add(s); };
}

std::string TrajectoryRecorder::ToCsv() const {
  std::string header;
  for (const auto& name : JointColumns(joints_)) header += (header.empty() ? "" : ",") + name;
  for (int i = 1; i <= joints_; ++i) header += ",q" + std::to_string(i) + "_ref";
  for (const auto& name : signal_names_) header += "," + name;
  return header + "\n" + body_;
}

namespace {

// How finely a file's stamps are printed, inferred from the digits of their shortest decimals (a
// stamp parsed from "100.02" reads back as "100.02"; trailing zeros a %g format drops are no
// digits): the most significant digits and the most decimals any stamp of the file shows. A stamp
// printed with `significant` digits (%.5g) is rounded to a unit that grows with its magnitude;
// one printed with `decimals` decimals (%.3f), to a fixed unit. A stamp's resolution is the
// coarser of the two units (each is at most the true one), so that rounding by either format is
// recognized and a shortest round-trip log (17 digits) has a resolution near its rounding error.
struct StampDigits {
  int significant = 0, decimals = 0;

  void Add(double t) {
    if (t == 0) return;
    char buffer[40];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, t, std::chars_format::scientific).ptr;
    const std::string_view text(buffer, static_cast<size_t>(end - buffer));
    const size_t e = text.find('e');
    int digits = 0;
    for (size_t i = 0; i < e; ++i) digits += text[i] >= '0' && text[i] <= '9';
    int exponent = 0;
    std::from_chars(text.data() + e + (text[e + 1] == '+' ? 2 : 1), end, exponent);
    significant = std::max(significant, digits);
    decimals = std::max(decimals, digits - 1 - exponent);
  }

  /// The unit of the last printed digit at t [s].
  double Resolution(double t) const {
    const double fixed = std::pow(10.0, -decimals);
    if (t == 0 || significant == 0) return fixed;
    return std::max(fixed, std::pow(10.0, std::floor(std::log10(std::abs(t))) - significant + 1));
  }
};

// A column's digits, the blocks in parallel (a maximum: the same for any split).
StampDigits DigitsOf(const ColumnView& t) {
  return tbb::parallel_reduce(
      tbb::blocked_range<long>(0, t.size, 4096), StampDigits{},
      [&](const tbb::blocked_range<long>& range, StampDigits d) {
        for (long r = range.begin(); r < range.end(); ++r) d.Add(t[r]);
        return d;
      },
      [](StampDigits a, const StampDigits& b) {
        a.significant = std::max(a.significant, b.significant), a.decimals = std::max(a.decimals, b.decimals);
        return a;
      });
}

// One episode as read: times, file lines (for messages), states and inputs.
struct RawEpisode {
  std::string source;
  StampDigits digits;  // of the episode's file
  std::vector<double> t;
  std::vector<long> lines;
  MatrixX x, u;
};

// One file's episodes, read from its rows window by window in file order (a whole table is one
// window). Episodes are the runs of equal `episode` values (the whole file without that column).
// Scan takes every window first: episode ids, stamps and file lines. Fill then takes every window
// again for the states and inputs, which go straight to their episodes' matrices, sized by the
// scan. Finish checks the stamps, which needs the file's printed resolution. A file held whole is
// scanned and filled from the same table; a large file is read twice rather than held twice.
class FileEpisodes {
 public:
  FileEpisodes(const std::vector<std::string>& state_names, const std::vector<std::string>& input_names)
      : state_names_(state_names), input_names_(input_names) {}

  void Scan(const TableView& table) {
    const ColumnView& t = table.columns[table.Column("t")];
    for (const auto& name : state_names_) table.Column(name);  // a missing column is named at once
    for (const auto& name : input_names_) table.Column(name);
    const ColumnView* episode = table.HasColumn("episode") ? &table.columns[table.Column("episode")] : nullptr;
    const StampDigits digits = DigitsOf(t);
    digits_.significant = std::max(digits_.significant, digits.significant);
    digits_.decimals = std::max(digits_.decimals, digits.decimals);
    for (long r = 0; r < table.rows(); ++r) {
      const double id = episode ? (*episode)[r] : 0;
      KOOPCTL_THROW_UNLESS(std::floor(id) == id, table.source << ": line " << table.Line(r)
                                                              << ", column episode: expected an integer, got "
                                                              << FormatDouble(id));
      if (episodes_.empty() || id != last_id_) {
        episodes_.emplace_back();
        episodes_.back().source = table.source;
      }
      last_id_ = id;
      episodes_.back().t.push_back(t[r]);
      episodes_.back().lines.push_back(table.Line(r));
    }
  }

  void Fill(const TableView& table) {
    if (filled_ == 0) {
      for (auto& e : episodes_) {
        const long n = static_cast<long>(e.t.size());
        e.x.resize(n, static_cast<long>(state_names_.size()));
        e.u.resize(n, static_cast<long>(input_names_.size()));
      }
    }
    // The window's rows episode by episode, column by column (the matrices are column-major).
    for (long r = 0; r < table.rows();) {
      RawEpisode& e = episodes_[next_];
      const long rows = std::min(table.rows() - r, static_cast<long>(e.t.size()) - offset_);
      auto copy = [&](const std::vector<std::string>& names, MatrixX* to) {
        for (size_t c = 0; c < names.size(); ++c) {
          const ColumnView& from = table.columns[table.Column(names[c])];
          double* out = to->col(static_cast<long>(c)).data() + offset_;
          for (long k = 0; k < rows; ++k) out[k] = from[r + k];
        }
      };
      copy(state_names_, &e.x);
      copy(input_names_, &e.u);
      r += rows, offset_ += rows, filled_ += rows;
      if (offset_ == static_cast<long>(e.t.size())) ++next_, offset_ = 0;
    }
  }

  // Within an episode time must increase. Stamps printed more coarsely than the step repeat (128 Hz
  // at 100 s with %.5g: 0.01 s); an equal stamp is rounding then, and the grid check still holds
  // each to its place.
  std::vector<RawEpisode> Finish() {
    for (auto& e : episodes_) {
      e.digits = digits_;
      const auto& t = e.t;
      const size_t n = t.size();
      const double mean_step = n > 1 ? (t.back() - t.front()) / static_cast<double>(n - 1) : 0;
      for (size_t k = 1; k < n; ++k) {
        const bool repeats = mean_step > 0 && t[k] == t[k - 1] && digits_.Resolution(t[k]) >= mean_step;
        KOOPCTL_THROW_UNLESS(t[k] > t[k - 1] || repeats, e.source << ": line " << e.lines[k] << ", column t: time "
                                                                  << FormatDouble(t[k]) << " does not increase (previous "
                                                                  << FormatDouble(t[k - 1]) << ")");
      }
    }
    return std::move(episodes_);
  }

 private:
  const std::vector<std::string>& state_names_;
  const std::vector<std::string>& input_names_;
  StampDigits digits_;
  std::vector<RawEpisode> episodes_;
  double last_id_ = 0;
  size_t next_ = 0;   // the episode Fill writes next
  long offset_ = 0;   // its next row
  long filled_ = 0;
};

std::vector<RawEpisode> EpisodesOf(const TableView& table, const std::vector<std::string>& state_names,
                                   const std::vector<std::string>& input_names) {
  FileEpisodes episodes(state_names, input_names);
  episodes.Scan(table);
  episodes.Fill(table);
  return episodes.Finish();
}

std::vector<RawEpisode> ReadEpisodes(const std::filesystem::path& file, const std::vector<std::string>& state_names,
                                     const std::vector<std::string>& input_names, size_t window_bytes) {
  if (IsMatFile(file)) return EpisodesOf(TableView::Of(ReadMatTable(file)), state_names, input_names);
  FileEpisodes episodes(state_names, input_names);
  CsvTable first;  // the only window of a small file: filled from as it is
  int windows = 0;
  ReadCsvWindows(file, window_bytes, [&](CsvTable& window) {
    episodes.Scan(TableView::Of(window));
    if (++windows == 1) first = std::move(window);
  });
  if (windows == 1) {
    episodes.Fill(TableView::Of(first));
  } else {
    first = CsvTable{};
    ReadCsvWindows(file, window_bytes, [&](CsvTable& window) { episodes.Fill(TableView::Of(window)); });
  }
  return episodes.Finish();
}

// The uniform grid that fits the stamps best (least squares): one step dt for all episodes, and
// each episode's start t0[i]; stamp k of episode i belongs at t0[i] + k dt.
struct Grid {
  double dt = 0;
  std::vector<double> t0;
};

Grid FitGrid(const std::vector<RawEpisode>& episodes) {
  // dt = Σ (k - k̄)(t_k - t̄) / Σ (k - k̄)², over every episode about its own means.
  double sxy = 0, sxx = 0;
  std::vector<double> mean_t(episodes.size());
  for (size_t i = 0; i < episodes.size(); ++i) {
    const auto& t = episodes[i].t;
    const double n = static_cast<double>(t.size()), mean_k = (n - 1) / 2;
    double sum = 0;
    for (const double v : t) sum += v;
    mean_t[i] = sum / n;
    for (size_t k = 0; k < t.size(); ++k) {
      const double dk = static_cast<double>(k) - mean_k;
      sxy += dk * (t[k] - mean_t[i]), sxx += dk * dk;
    }
  }
  Grid grid;
  grid.dt = sxy / sxx;
  for (size_t i = 0; i < episodes.size(); ++i) {
    grid.t0.push_back(mean_t[i] - grid.dt * (static_cast<double>(episodes[i].t.size()) - 1) / 2);
  }
  return grid;
}

// The episode on the grid t_0 + k dt up to its last time. States: linear between the samples
// around each grid time. Inputs: a logged input acts from its sample to the next (zero-order
// hold), so grid step k gets the mean of that held signal over [t_k, t_k + dt) — the input that
// acted on the step; the last grid point, with no step after it, the value held at it. (Taking
// the value held *at* t_k instead would hand a step the previous input whenever its sample came
// a little late.)
void ResampleLinear(const RawEpisode& ep, double dt, MatrixX* x, MatrixX* u) {
  const double t0 = ep.t.front(), span = ep.t.back() - t0;
  const size_t n_raw = ep.t.size();
  // 1e-9 dt: a grid point that lands on the last sample up to rounding is kept.
  const long n = static_cast<long>(std::floor(span / dt + 1e-9)) + 1;
  x->resize(n, ep.x.cols());
  u->resize(n, ep.u.cols());
  size_t j = 0;  // ep.t[j] <= grid time < ep.t[j + 1]
  for (long k = 0; k < n; ++k) {
    const double a = std::min(t0 + static_cast<double>(k) * dt, ep.t.back()), b = a + dt;
    while (j + 1 < n_raw && ep.t[j + 1] <= a) ++j;
    if (j + 1 < n_raw) {
      const double w = (a - ep.t[j]) / (ep.t[j + 1] - ep.t[j]);
      x->row(k) = (1 - w) * ep.x.row(static_cast<long>(j)) + w * ep.x.row(static_cast<long>(j + 1));
    } else {
      x->row(k) = ep.x.row(static_cast<long>(j));
    }
    if (k + 1 == n || ep.u.cols() == 0) {
      u->row(k) = ep.u.row(static_cast<long>(j));
      continue;
    }
    u->row(k).setZero();
    for (size_t i = j; i < n_raw; ++i) {
      const double from = std::max(a, ep.t[i]), to = i + 1 < n_raw ? std::min(b, ep.t[i + 1]) : b;
      if (to > from) u->row(k) += ((to - from) / dt) * ep.u.row(static_cast<long>(i));
      if (i + 1 >= n_raw || ep.t[i + 1] >= b) break;
    }
  }
}

// Every table's episodes, in order, as one data set: the sample time, the grid check, resampling.
koopman::Trajectories Assemble(std::vector<std::vector<RawEpisode>> per_table, const std::vector<std::string>& state_names,
                               const std::vector<std::string>& input_names, const koopman::TimeOptions& time) {
  koopman::Trajectories out;
  out.state_names = state_names;
  out.input_names = input_names;
  std::vector<RawEpisode> episodes;
  for (auto& more : per_table) {
    if (!more.empty()) out.source += (out.source.empty() ? "" : ", ") + more.front().source;
    for (auto& e : more) episodes.push_back(std::move(e));
  }
  // dt is the mean step: the total time spanned over the total number of steps.
  double span = 0;
  long steps = 0;
  for (const auto& e : episodes) span += e.t.back() - e.t.front(), steps += static_cast<long>(e.t.size()) - 1;
  KOOPCTL_THROW_UNLESS(steps > 0, out.source << ": no episode has two samples; cannot tell the sample time");
  out.dt = span / static_cast<double>(steps);
  const Grid grid = FitGrid(episodes);
  // Each stamp against its place on the grid: within half its printed resolution (rounding) plus
  // time.tolerance · dt. The worst stamp is the one named.
  double worst = 0, worst_excess = 0, worst_deviation = 0, coarsest = 0;
  const RawEpisode* worst_episode = nullptr;
  size_t worst_row = 0;
  for (size_t i = 0; i < episodes.size(); ++i) {
    const RawEpisode& e = episodes[i];
    for (size_t k = 0; k < e.t.size(); ++k) {
      const double deviation = std::abs(e.t[k] - (grid.t0[i] + static_cast<double>(k) * grid.dt));
      worst = std::max(worst, deviation / grid.dt);
      if (deviation <= time.tolerance * grid.dt) continue;  // within the tolerance at any resolution
      const double excess = deviation - (e.digits.Resolution(e.t[k]) / 2 + time.tolerance * grid.dt);
      if (excess > worst_excess) worst_excess = excess, worst_deviation = deviation, worst_episode = &e, worst_row = k;
    }
    // The resolution grows with |t|: the coarsest is at an end.
    coarsest = std::max({coarsest, e.digits.Resolution(e.t.front()), e.digits.Resolution(e.t.back())});
  }
  if (worst_episode && time.resample == koopman::Resample::kNone) {
    const RawEpisode& e = *worst_episode;
    const double stamp = e.t[worst_row], resolution = e.digits.Resolution(stamp);
    KOOPCTL_THROW(e.source << ": line " << e.lines[worst_row] << ", column t: time " << FormatDouble(stamp)
                           << " s is off the uniform grid t0 + k dt (dt " << FormatDouble(grid.dt) << " s) by "
                           << worst_deviation << " s, above half its printed resolution " << resolution
                           << " s plus time.tolerance " << time.tolerance
                           << " dt; set time.resample \"linear\" to put the log on a uniform grid");
  }
  long samples_read = 0;
  for (auto& e : episodes) {
    samples_read += static_cast<long>(e.t.size());
    if (time.resample == koopman::Resample::kLinear) {
      MatrixX x, u;
      ResampleLinear(e, out.dt, &x, &u);
      out.states.push_back(std::move(x));
      out.inputs.push_back(std::move(u));
    } else {
      out.states.push_back(std::move(e.x));
      out.inputs.push_back(std::move(e.u));
    }
  }
  koopman::TimeRecord record;
  record.options = time;
  record.mean_step = out.dt;
  record.max_relative_deviation = worst;
  if (time.resample != koopman::Resample::kNone) {
    record.samples_read = samples_read;
    record.samples_resampled = out.samples();
  }
  out.time = record.ToJson();
  // How the stamps' rounding was judged (fit.time is an open record).
  int significant = 0, decimals = 0;
  for (const auto& e : episodes) significant = std::max(significant, e.digits.significant), decimals = std::max(decimals, e.digits.decimals);
  out.time["resolution"] = {{"significant_digits", significant}, {"decimals", decimals}, {"coarsest", coarsest},
                            {"inferred_from", "the digits of each stamp's shortest decimal, per file"}};
  out.Validate();
  return out;
}

}  // namespace

koopman::Trajectories ReadTrajectories(const std::vector<std::filesystem::path>& files,
                                       const std::vector<std::string>& state_names,
                                       const std::vector<std::string>& input_names, const koopman::TimeOptions& time,
                                       size_t window_bytes) {
  KOOPCTL_THROW_UNLESS(!files.empty(), "identify: expected at least one data file");
  // CSV files are read in parallel (each also in parallel chunks); MATLAB files one at a time
  // (HDF5 is not thread-safe). The first error in the order of the files is the one thrown.
  std::vector<std::vector<RawEpisode>> episodes(files.size());
  std::vector<std::exception_ptr> errors(files.size());
  auto read = [&](size_t i) {
    try {
      episodes[i] = ReadEpisodes(files[i], state_names, input_names, window_bytes);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  tbb::parallel_for(size_t{0}, files.size(), [&](size_t i) {
    if (!IsMatFile(files[i])) read(i);
  });
  for (size_t i = 0; i < files.size(); ++i) {
    if (IsMatFile(files[i])) read(i);
  }
  for (const auto& error : errors) {
    if (error) std::rethrow_exception(error);
  }
  return Assemble(std::move(episodes), state_names, input_names, time);
}

TableView TableView::Of(const CsvTable& table) {
  TableView view;
  view.source = table.source;
  view.header = table.header;
  for (const auto& column : table.columns) view.columns.push_back({column.data(), static_cast<long>(column.size())});
  view.lines = &table.lines;
  return view;
}

int TableView::Column(const std::string& name) const {
  for (size_t c = 0; c < header.size(); ++c) {
    if (header[c] == name) return static_cast<int>(c);
  }
  const std::string near = NearestWord(name, header);
  KOOPCTL_THROW(source << ": missing column \"" << Echo(name) << "\""
                       << (near.empty() ? "" : " (did you mean \"" + near + "\"?)"));
}

bool TableView::HasColumn(const std::string& name) const {
  return std::find(header.begin(), header.end(), name) != header.end();
}

koopman::Trajectories TrajectoriesFromTables(const std::vector<CsvTable>& tables,
                                             const std::vector<std::string>& state_names,
                                             const std::vector<std::string>& input_names,
                                             const koopman::TimeOptions& time) {
  std::vector<TableView> views;
  for (const auto& table : tables) views.push_back(TableView::Of(table));
  return TrajectoriesFromViews(views, state_names, input_names, time);
}

koopman::Trajectories TrajectoriesFromViews(const std::vector<TableView>& tables,
                                            const std::vector<std::string>& state_names,
                                            const std::vector<std::string>& input_names,
                                            const koopman::TimeOptions& time) {
  KOOPCTL_THROW_UNLESS(!tables.empty(), "identify: expected at least one data table");
  std::vector<std::vector<RawEpisode>> episodes;
  for (const auto& table : tables) episodes.push_back(EpisodesOf(table, state_names, input_names));
  return Assemble(std::move(episodes), state_names, input_names, time);
}

}  // namespace koopctl::io
