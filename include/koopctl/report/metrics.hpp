#pragma once
// Tracking and effort metrics of a closed-loop run, accumulated sample by sample (an Observer of
// sim::Simulate), per joint, with e = q_d - q:
//   iae = ∫|e| dt, ise = ∫e² dt, itae = ∫t|e| dt      trapezoid rule over the control samples
//   rmse = sqrt(ise / duration), max_abs_error = max |e_k|
//   effort = ∫τ² dt                                    exact for the zero-order-held torque
//   max_abs_torque = max |τ_k|, torque_variation = Σ|τ_k - τ_k-1| (the chattering index)
//   max_abs_commanded_torque = max |τ_cmd,k| (what the controller asked for, before the plant's limit)
//   saturation_time = time the torque limit clipped the command: Σ over held intervals
//                     [t_k, t_k+1) with τ_k ≠ τ_cmd,k (JSON also under the older key time_saturated)
//   max_abs_error_after[t] = max |e_k| over the samples t_k >= t (requested times only)
//   error_at[t] = e(t), linearly interpolated between samples (the paper quotes e1 at t = 4 s).

#include <map>
#include <vector>

#include "koopctl/core/config.hpp"
#include "koopctl/sim/simulation.hpp"

namespace koopctl::report {

struct Metrics {
  Vec2 iae = Vec2::Zero(), ise = Vec2::Zero(), itae = Vec2::Zero(), rmse = Vec2::Zero();
  Vec2 max_abs_error = Vec2::Zero(), effort = Vec2::Zero(), max_abs_torque = Vec2::Zero();
  Vec2 torque_variation = Vec2::Zero(), saturation_time = Vec2::Zero();
  Vec2 max_abs_commanded_torque = Vec2::Zero();
  std::map<double, Vec2> error_at;  ///< only the requested times the run reached
  std::map<double, Vec2> max_abs_error_after;  ///< zero for a requested time the run never reached
  double duration = 0;              ///< t of the last sample - t of the first
  /// Per-joint arrays under the contract keys; error_at keyed by the shortest decimal of t ("4").
  Json ToJson() const;
};

class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(std::vector<double> error_times = {4.0},
                              std::vector<double> error_after_times = {});
  void Add(const sim::Sample& sample);
  sim::Observer AsObserver();
  Metrics Result() const;

 private:
  std::vector<double> error_times_, error_after_times_;
  Metrics m_;
  bool started_ = false;
  double t0_ = 0, t_prev_ = 0;
  Vec2 e_prev_, tau_prev_;
  Vec2 saturated_mask_prev_ = Vec2::Zero();
};

}  // namespace koopctl::report
