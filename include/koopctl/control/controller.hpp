#pragma once
// The controller interface. A controller is sampled by the simulator every control period T with
// zero-order hold: at t_k = k T it sees the measured state and the reference and returns the joint
// torque held on [t_k, t_k+1). Fixed parameters live in the controller object; working state
// (integrals, fractional histories) is reset by Reset() so that a run repeats exactly.
//
// Implementations: control/controllers/*.hpp; all are built by the one factory in factory.hpp.

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "koopctl/core/config.hpp"
#include "koopctl/core/types.hpp"

namespace koopctl::model {
class LinearPlant;
}

namespace koopctl::control {

/// The reference at any time, for controllers that look ahead (koopman_mpc). sim::Reference
/// implements it; the closed loop passes its reference as ControlInput::preview.
class ReferencePreview {
 public:
  virtual ~ReferencePreview() = default;
  /// q_d(t) and q̇_d(t), N each.
  virtual void Preview(double t, JointVec* q, JointVec* dq) const = 0;
};

/// Everything a controller may read at a sample.
struct ControlInput {
  double t = 0;       ///< sample time t_k [s]
  JointVec q, dq;     ///< measured joint angles [rad] and velocities [rad/s], N each
  JointVec q_ref, dq_ref, ddq_ref;  ///< reference and its first two derivatives
  /// The reference over future times; null when the caller gives only the current sample (a
  /// look-ahead controller then extrapolates q_ref, dq_ref, ddq_ref).
  const ReferencePreview* preview = nullptr;
};

class Controller {
 public:
  virtual ~Controller() = default;

  /// Torque [N·m] to hold until the next sample. Called once per sample, in time order.
  virtual JointVec Compute(const ControlInput& in) = 0;
  /// Forgets all working state: the next Compute() starts a run from scratch.
  virtual void Reset() = 0;
  virtual std::unique_ptr<Controller> Clone() const = 0;
  /// Controller type, e.g. "pid" (the problem file's `type`).
  virtual std::string type() const = 0;

  /// Names of extra signals recorded in the trajectory (e.g. the sliding surface s1, s2).
  virtual std::vector<std::string> SignalNames() const { return {}; }
  /// Writes the signals of the last Compute(), SignalNames().size() values.
  virtual void Signals(std::span<double> out) const { (void)out; }
  /// What a report must say about runs of this controller (e.g. that it acts on a model, not the
  /// arm, or that its law is not a sliding mode); empty when nothing.
  virtual std::string Note() const { return {}; }
  /// The plant this controller drives instead of the arm, or nullptr (the arm). A controller with
  /// one (the paper's model-space KFOSMC) returns that plant's input, model::LinearPlant::
  /// num_inputs() entries, from Compute(); the simulator then integrates the linear plant.
  virtual const model::LinearPlant* LinearModel() const { return nullptr; }
  /// What the run report adds about the controller's run (after it), e.g. koopman_mpc's solver
  /// statistics; null when nothing. Wall times go under a `timing` key only.
  virtual Json RunReport() const { return nullptr; }

  /// The gains SetGain() changes on a built controller, by their problem-file keys (e.g. "kp").
  /// A tuner sets these between runs instead of rebuilding the controller from its file.
  virtual std::vector<std::string> GainNames() const { return {}; }
  /// Sets gain `name` to `value` on joint `joint` (0-based), or on every joint when joint < 0
  /// (the only choice for a scalar gain such as mu). The controller ends as if it had been built
  /// with that value; working state is left for the next Reset(). Throws InputError, naming
  /// `where`.name, for a name not in GainNames(), a joint given to a scalar gain, or a value the
  /// controller's parameter check rejects (the controller is then unchanged).
  virtual void SetGain(const std::string& name, int joint, double value, const std::string& where);
};

/// Throws InputError "where.key[i]: expected a finite value ... , got v" unless every entry of
/// `gain` is finite and >= 0 (> 0 with `positive`). Gains may still be one value for every joint.
void CheckJointGain(const JointVec& gain, const std::string& where, const char* key, bool positive = false);

/// Writes `value` into entry `joint` of `gain` (every entry when joint < 0). Throws InputError
/// naming `where` for a joint the gain does not have.
void SetJointGain(JointVec& gain, int joint, double value, const std::string& where);

}  // namespace koopctl::control
