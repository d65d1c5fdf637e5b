#include "koopctl/io/trajectory.hpp"

#include "koopctl/core/csv.hpp"
#include "koopctl/core/error.hpp"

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

}  // namespace koopctl::io
