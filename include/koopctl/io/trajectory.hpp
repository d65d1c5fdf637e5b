#pragma once
// Trajectory CSV (contract): header `t,q1,q2,dq1,dq2,tau1,tau2,q1_ref,q2_ref` followed by the
// controller's signals (e.g. `s1,s2`), one row every `stride` control samples, numbers as
// shortest round-trip decimals so that the same run gives the same bytes.

#include <string>
#include <vector>

#include "koopctl/sim/simulation.hpp"

namespace koopctl::io {

class TrajectoryRecorder {
 public:
  TrajectoryRecorder(std::vector<std::string> signal_names, long stride);
  void Add(const sim::Sample& sample);
  sim::Observer AsObserver();
  std::string ToCsv() const;
  long rows() const { return rows_; }

 private:
  std::vector<std::string> signal_names_;
  long stride_;
  long seen_ = 0, rows_ = 0;
  std::string body_;
};

}  // namespace koopctl::io
