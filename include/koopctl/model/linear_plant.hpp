#pragma once
// A linear plant dy/dt = K y + u: the second plant kind the simulator integrates, beside the
// manipulator. Its state y = (q1..qN, dq1..dqN) is read like an arm's, so runs on it are recorded
// and scored like any other; its input u has one entry per state (2N), not one per joint. It is
// what the paper's model-space KFOSMC drives (control/controllers/kfosmc.hpp): the identified
// generator K used as a continuous-time model. It has no torque limit and no disturbance input.

#include "koopctl/core/error.hpp"
#include "koopctl/core/types.hpp"

namespace koopctl::model {

class LinearPlant {
 public:
  /// `K` is 2N x 2N with 2N <= kMaxJoints (the input is carried in a JointVec); throws InputError
  /// naming `where` otherwise.
  LinearPlant(MatrixX K, const std::string& where) : K_(std::move(K)) {
    KOOPCTL_THROW_UNLESS(K_.rows() == K_.cols() && K_.rows() % 2 == 0 && K_.rows() > 0 && K_.rows() <= kMaxJoints,
                         where << ": expected a square generator K of 2N rows (2 <= 2N <= " << kMaxJoints
                               << "), got " << K_.rows() << " x " << K_.cols());
  }

  int num_joints() const { return static_cast<int>(K_.rows() / 2); }
  int num_inputs() const { return static_cast<int>(K_.rows()); }
  const MatrixX& K() const { return K_; }
  /// dy/dt at state y under input u (2N entries each; no allocation).
  StateVec Derivative(const StateVec& y, const JointVec& u) const { return K_.lazyProduct(y) + u; }

 private:
  MatrixX K_;
};

}  // namespace koopctl::model
