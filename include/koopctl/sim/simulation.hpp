#pragma once
// Closed-loop simulation of a manipulator with a sampled controller.
//
// Samples t_k = k T, k = 0..N, N = t_final / T (T the control period). At each t_k the controller
// sees the measured state x(t_k) and the reference, and its torque τ_k is held (zero-order hold)
// on [t_k, t_k+1) while the plant q̈ = M⁻¹(sat(τ_k) + d(t) - h - G - F) is integrated: by RK4
// substeps of at most `max_step`, or by adaptive Dormand–Prince 5(4) across the interval (the
// torque is constant there, so the right-hand side is smooth). Every sample is passed to the
// observers (metrics, recorders) in time order.
//
// Divergence — a non-finite state or torque, |q̇| beyond `max_velocity`, or a collapsed adaptive
// step — ends the run with status kDiverged and its time: a result, not an exception.

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "koopctl/control/controller.hpp"
#include "koopctl/core/schema.hpp"
#include "koopctl/model/manipulator_plant.hpp"
#include "koopctl/sim/disturbance.hpp"
#include "koopctl/sim/reference.hpp"

namespace koopctl::sim {

enum class Integrator { kRk4, kDormandPrince };
inline std::span<const schema::Choice<Integrator>> Choices(Integrator) {
  static constexpr schema::Choice<Integrator> kNames[] = {{Integrator::kRk4, "rk4"},
                                                          {Integrator::kDormandPrince, "dopri5"},
                                                          {Integrator::kDormandPrince, "ode45", true},
                                                          {Integrator::kDormandPrince, "dormand_prince", true}};
  return kNames;
}

struct SimOptions {
  double t_final = 20;         ///< [s], > 0
  double control_period = 1e-4;  ///< T [s], > 0
  Integrator integrator = Integrator::kRk4;
  double max_step = 1e-3;      ///< RK4 substep bound [s]
  double rtol = 1e-8, atol = 1e-10;  ///< Dormand–Prince tolerances
  double max_velocity = 1e3;   ///< |q̇| [rad/s] beyond which the run counts as diverged
  double max_steps = 1e8;      ///< refuse runs whose step count would exceed this
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("t_final", &t_final, "end time [s]").In(Range::Positive()));
    a->Visit(schema::Nvp("control_period", &control_period, "control period T [s] (zero-order hold)")
                 .In(Range::Positive()));
    a->Visit(schema::Nvp("integrator", &integrator, "fixed-step RK4 or adaptive Dormand–Prince 5(4)"));
    a->Visit(schema::Nvp("max_step", &max_step, "RK4 substep bound [s]").In(Range::Positive()));
    a->Visit(schema::Nvp("rtol", &rtol, "Dormand–Prince relative tolerance").In(Range::Positive()));
    a->Visit(schema::Nvp("atol", &atol, "Dormand–Prince absolute tolerance").In(Range::Positive()));
    a->Visit(schema::Nvp("max_velocity", &max_velocity, "|dq| [rad/s] beyond which the run counts as diverged")
                 .In(Range::Positive()));
    a->Visit(schema::Nvp("max_steps", &max_steps, "refuse runs whose integrator step count would exceed this")
                 .In(Range::Positive()));
  }
  /// Number of control samples N (t_final / T, rounded when within 1e-9 of an integer).
  long samples() const;
  /// RK4 substeps per control period.
  int substeps() const;
  /// Throws InputError naming the key (under `where`) and the bad value, including a run whose
  /// step count would exceed max_steps.
  void Validate(const std::string& where = "simulation") const;
};

Integrator ParseIntegrator(const std::string& text, const std::string& key);

/// One control sample, as seen by the observers. It refers to the loop's values (valid during the
/// observer call only: copy what you keep), so that passing it on copies nothing.
struct Sample {
  double t;
  const JointVec &q, &dq;
  const JointVec& tau;          ///< torque applied to the plant (after saturation)
  const JointVec& tau_command;  ///< torque the controller asked for
  const ReferenceSample& ref;
  std::span<const double> signals;  ///< the controller's extra signals at this sample
};

using Observer = std::function<void(const Sample&)>;

enum class SimStatus { kOk, kDiverged };
inline std::span<const schema::Choice<SimStatus>> Choices(SimStatus) {
  static constexpr schema::Choice<SimStatus> kNames[] = {{SimStatus::kOk, "ok"}, {SimStatus::kDiverged, "diverged"}};
  return kNames;
}
inline std::string ToString(SimStatus status) { return schema::ToName(status); }

struct SimResult {
  SimStatus status = SimStatus::kOk;
  double t_end = 0;      ///< last sample time reached
  long samples = 0;      ///< samples passed to the observers
  std::string message;   ///< why the run diverged (empty when ok)
  JointVec q_final, dq_final;  ///< state at the last sample passed to the observers
  long integrator_steps = 0;
};

struct InitialState {
  JointVec q = JointVec::Zero(1), dq = JointVec::Zero(1);  ///< sized to the plant once it is built
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("q", &q, "joint angles at t = 0 [rad]").Required());
    a->Visit(schema::Nvp("dq", &dq, "joint velocities at t = 0 [rad/s]"));
  }
};

/// Runs the closed loop. The controller is Reset() first; x0, the reference and the disturbance
/// have the plant's joint count. A controller with a LinearModel() drives that linear plant instead
/// of `plant` (no saturation, no disturbance; the samples' tau are the first N entries of its input). The plant is only read: its working data are made here, so one
/// plant serves any number of concurrent runs. The loop allocates nothing per step (observers
/// aside). Throws InputError if options are invalid.
SimResult Simulate(const model::ManipulatorPlant& plant, control::Controller& controller,
                   const Reference& reference, const Disturbance& disturbance,
                   const InitialState& x0, const SimOptions& options,
                   const std::vector<Observer>& observers);

}  // namespace koopctl::sim
