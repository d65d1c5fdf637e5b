#pragma once
// Constraints of a tuning task: metrics of the simulated runs that must stay below a limit in
// every scenario. Problem-file key `tuning.<controller>.constraints`, a list of
//   {"metric": "max_abs_commanded_torque", "max": 50}        per joint [N·m]
//   {"metric": "max_abs_torque", "max": 50}                  per joint, applied torque [N·m]
//   {"metric": "saturation_time", "max": 0.02}               per joint [s] (report/metrics.hpp)
//   {"metric": "max_abs_error", "max": 0.5}                  per joint [rad]
//   {"metric": "max_abs_error_after", "t": 5, "max": 0.05}   per joint, samples t_k >= t [rad]
//   {"metric": "diverged", "max": 0}                         1 if any scenario diverged, else 0
// A per-joint metric without "joint" (0 or 1) stands for one constraint per joint. Each one is
//   g(θ) = max_s m_s(θ) - max <= 0,
// the worst scenario's value against the limit, handed to NLopt as an inequality constraint
// (tune/tuner.hpp). It never enters the cost.

#include <optional>
#include <string>
#include <vector>

#include "koopctl/core/config.hpp"
#include "koopctl/report/metrics.hpp"

namespace koopctl::tune {

struct Constraint {
  std::string metric;
  std::optional<int> joint;  ///< for a per-joint metric; always set after Expand()
  double max = 0;
  std::optional<double> t;   ///< max_abs_error_after only
  /// "saturation_time[0]", "max_abs_error_after(5)[1]", "diverged".
  std::string Label() const;
  Json ToJson() const;
  /// The metric's value in one run.
  double Value(const report::Metrics& metrics, bool diverged) const;
};

/// The supported metric names.
const std::vector<std::string>& ConstraintMetrics();

/// Reads the `constraints` list (null or absent: none) and expands per-joint entries into one
/// constraint per joint. InputError names `where`[i].key: an unknown metric (nearest suggested),
/// a missing or non-finite max, a `t` given to a metric that takes none or missing from one that
/// needs it.
std::vector<Constraint> ReadConstraints(const Json* list, const std::string& source, const std::string& where);

/// The times at which max_abs_error_after is needed (for report::MetricsAccumulator).
std::vector<double> ErrorAfterTimes(const std::vector<Constraint>& constraints);

}  // namespace koopctl::tune
