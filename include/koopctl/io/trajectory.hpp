#pragma once
// Trajectory CSV (contract): header on the first line (pandas.read_csv and numpy.genfromtxt(names=True)
// read it with defaults), `t, q1..qN, dq1..dqN, tau1..tauN, q1_ref..qN_ref` (core/joint_names.hpp)
// followed by the controller's signals (e.g. `s1,s2`), one row every `stride` control samples, numbers as
// shortest round-trip decimals so that the same run gives the same bytes.

#include <filesystem>
#include <string>
#include <vector>

#include "koopctl/core/csv.hpp"
#include "koopctl/koopman/config.hpp"
#include "koopctl/koopman/trajectories.hpp"
#include "koopctl/sim/simulation.hpp"

namespace koopctl::io {

class TrajectoryRecorder {
 public:
  TrajectoryRecorder(int joints, std::vector<std::string> signal_names, long stride);
  void Add(const sim::Sample& sample);
  sim::Observer AsObserver();
  std::string ToCsv() const;
  long rows() const { return rows_; }

 private:
  int joints_;
  std::vector<std::string> signal_names_;
  long stride_;
  long seen_ = 0, rows_ = 0;
  std::string body_;
};

/// Reads trajectory files (CSV or MATLAB, io/data_table.hpp) for identification: the named state and input columns (any order in the
/// file), split into episodes by the optional integer `episode` column (anywhere in the header;
/// each file starts new episodes). Within an episode time must increase (a stamp may repeat the
/// previous one where its printed resolution is at least the episode's mean step: 128 Hz printed
/// with %.5g from 100 s on). The sample time dt is the mean step over every episode of every file.
/// Each stamp is checked against the uniform grid that fits the stamps best (least squares: one dt,
/// one start per episode): it must lie within half its printed resolution plus time.tolerance · dt
/// of its place, unless time.resample is linear: then each episode is put on the grid t_0 + k dt
/// of the mean step (states interpolated linearly between the samples around each grid time;
/// inputs, held from each sample to the next as a zero-order hold, averaged over each grid step).
/// The printed resolution is inferred per file from the digits of the stamps' shortest decimals
/// (StampDigits in trajectory.cpp); fit.time records it. Errors name the file, line and column; a
/// stamp off the grid names its row, its time, the grid's dt and the deviation.
///
/// Memory: a CSV file larger than `window_bytes` is read twice, a window of text at a time (core/csv.hpp):
/// first the episodes, stamps and lines, then the states and inputs straight into their episodes. It
/// costs the episodes' matrices, stamps and file lines (56 bytes a sample for 4 states and 2 inputs)
/// and one window, not a table of the file beside them.
inline constexpr size_t kReadWindowBytes = size_t{64} << 20;
koopman::Trajectories ReadTrajectories(const std::vector<std::filesystem::path>& files,
                                       const std::vector<std::string>& state_names,
                                       const std::vector<std::string>& input_names,
                                       const koopman::TimeOptions& time = {}, size_t window_bytes = kReadWindowBytes);
/// As ReadTrajectories, on tables already read (or built in memory, as the Python module does).
koopman::Trajectories TrajectoriesFromTables(const std::vector<CsvTable>& tables,
                                             const std::vector<std::string>& state_names,
                                             const std::vector<std::string>& input_names,
                                             const koopman::TimeOptions& time = {});

/// A column of doubles in memory owned elsewhere (a table's column, a numpy array, strided or not).
struct ColumnView {
  const double* data = nullptr;
  long size = 0;
  long stride = 1;  ///< in elements
  double operator[](long r) const { return data[r * stride]; }
};

/// A table as views of its columns, so that arrays from memory are read where they are: the
/// reader copies each value once, into the episode it belongs to.
struct TableView {
  std::string source;
  std::vector<std::string> header;
  std::vector<ColumnView> columns;
  const std::vector<long>* lines = nullptr;  ///< file line of each row; null: row r is line r + 1

  static TableView Of(const CsvTable& table);
  long rows() const { return columns.empty() ? 0 : columns.front().size; }
  long Line(long r) const { return lines ? (*lines)[static_cast<size_t>(r)] : r + 1; }
  /// As CsvTable::Column (the same message).
  int Column(const std::string& name) const;
  bool HasColumn(const std::string& name) const;
};

/// As TrajectoriesFromTables, on views (every column of a view as long as its first).
koopman::Trajectories TrajectoriesFromViews(const std::vector<TableView>& tables,
                                            const std::vector<std::string>& state_names,
                                            const std::vector<std::string>& input_names,
                                            const koopman::TimeOptions& time = {});

}  // namespace koopctl::io
