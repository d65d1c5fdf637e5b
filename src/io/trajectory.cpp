#include "koopctl/io/trajectory.hpp"

#include "koopctl/core/csv.hpp"
#include "koopctl/io/data_table.hpp"
#include "koopctl/core/error.hpp"

#include <cmath>

namespace koopctl::io {

TrajectoryRecorder::TrajectoryRecorder(std::vector<std::string> signal_names, long stride)
    : signal_names_(std::move(signal_names)), stride_(stride) {
  KOOPCTL_DEMAND(stride_ >= 1);
}

void TrajectoryRecorder::Add(const sim::Sample& s) {
  if (seen_++ % stride_ != 0) return;
  const double values[] = {s.t,      s.q[0],   s.q[1],       s.dq[0],     s.dq[1],
                           s.tau[0], s.tau[1], s.ref.q[0],   s.ref.q[1]};
  bool first = true;
  for (double v : values) {
    if (!first) body_ += ',';
    body_ += FormatDouble(v);
    first = false;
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
  std::string header = "t,q1,q2,dq1,dq2,tau1,tau2,q1_ref,q2_ref";
  for (const auto& name : signal_names_) header += "," + name;
  return header + "\n" + body_;
}

koopman::Trajectories ReadTrajectories(const std::vector<std::filesystem::path>& files,
                                       const std::vector<std::string>& state_names,
                                       const std::vector<std::string>& input_names) {
  KOOPCTL_THROW_UNLESS(!files.empty(), "identify: expected at least one data file");
  std::vector<CsvTable> tables;
  for (const auto& file : files) tables.push_back(ReadDataTable(file));
  return TrajectoriesFromTables(tables, state_names, input_names);
}

koopman::Trajectories TrajectoriesFromTables(const std::vector<CsvTable>& tables,
                                             const std::vector<std::string>& state_names,
                                             const std::vector<std::string>& input_names) {
  KOOPCTL_THROW_UNLESS(!tables.empty(), "identify: expected at least one data table");
  koopman::Trajectories out;
  out.state_names = state_names;
  out.input_names = input_names;
  std::string dt_source;
  for (const auto& table : tables) {
    out.source += (out.source.empty() ? "" : ", ") + table.source;
    const auto& t = table.columns[table.Column("t")];
    std::vector<const std::vector<double>*> state_cols, input_cols;
    for (const auto& name : state_names) state_cols.push_back(&table.columns[table.Column(name)]);
    for (const auto& name : input_names) input_cols.push_back(&table.columns[table.Column(name)]);
    const std::vector<double>* episode =
        table.HasColumn("episode") ? &table.columns[table.Column("episode")] : nullptr;
    // Episodes are the runs of equal `episode` values (the whole file without that column).
    std::vector<long> starts{0};
    for (long r = 0; r < table.rows(); ++r) {
      if (!episode) break;
      const double id = (*episode)[r];
      KOOPCTL_THROW_UNLESS(std::floor(id) == id, table.source << ": line " << table.lines[r]
                                                              << ", column episode: expected an integer, got "
                                                              << FormatDouble(id));
      if (r > 0 && id != (*episode)[r - 1]) starts.push_back(r);
    }
    starts.push_back(table.rows());
    for (size_t e = 0; e + 1 < starts.size(); ++e) {
      const long begin = starts[e], end = starts[e + 1];
      for (long r = begin + 1; r < end; ++r) {
        const double step = t[r] - t[r - 1];
        KOOPCTL_THROW_UNLESS(step > 0, table.source << ": line " << table.lines[r] << ", column t: time "
                                                    << FormatDouble(t[r]) << " does not increase (previous "
                                                    << FormatDouble(t[r - 1]) << ")");
        if (out.dt == 0) {
          out.dt = step;
          dt_source = table.source + ": line " + std::to_string(table.lines[r]);
        }
        KOOPCTL_THROW_UNLESS(std::abs(step - out.dt) <= 1e-6 * out.dt,
                             table.source << ": line " << table.lines[r] << ", column t: step "
                                          << FormatDouble(step) << " s differs from the sample time "
                                          << FormatDouble(out.dt) << " s (" << dt_source
                                          << "); uniform sampling is required");
      }
      MatrixX x(end - begin, static_cast<long>(state_cols.size()));
      MatrixX u(end - begin, static_cast<long>(input_cols.size()));
      for (long r = begin; r < end; ++r) {
        for (size_t c = 0; c < state_cols.size(); ++c) x(r - begin, c) = (*state_cols[c])[r];
        for (size_t c = 0; c < input_cols.size(); ++c) u(r - begin, c) = (*input_cols[c])[r];
      }
      out.states.push_back(std::move(x));
      out.inputs.push_back(std::move(u));
    }
  }
  KOOPCTL_THROW_UNLESS(out.dt > 0, out.source << ": no episode has two samples; cannot tell the sample time");
  out.Validate();
  return out;
}

}  // namespace koopctl::io
