#pragma once
// Joint references q_d(t) with their first two derivatives, evaluated in continuous time.
//  - SineReference: q_d,i = offset_i + amplitude_i sin(ω_i t + phase_i), ω in rad/s (the paper's
//    q_d = sin t is amplitude 1, ω 1, phase 0, offset 0).
//  - ConstantReference: a set point.
//  - PiecewiseLinearReference: linear interpolation of knots (t_j, q_j), held constant outside;
//    q̇_d is the slope of the current segment and q̈_d = 0 (the slope jumps at knots).

#include <memory>
#include <vector>

#include "koopctl/control/controller.hpp"
#include "koopctl/core/types.hpp"

namespace koopctl::sim {

struct ReferenceSample {
  JointVec q, dq, ddq;
};

/// A reference is also the controllers' look-ahead (control::ReferencePreview, for koopman_mpc).
class Reference : public control::ReferencePreview {
 public:
  virtual ReferenceSample Eval(double t) const = 0;
  void Preview(double t, JointVec* q, JointVec* dq) const final {
    ReferenceSample s = Eval(t);
    *q = s.q;
    *dq = s.dq;
  }
};

class SineReference final : public Reference {
 public:
  SineReference(const JointVec& amplitude, const JointVec& omega, const JointVec& phase, const JointVec& offset);
  ReferenceSample Eval(double t) const override;

 private:
  JointVec amplitude_, omega_, phase_, offset_;
};

class ConstantReference final : public Reference {
 public:
  explicit ConstantReference(const JointVec& value) : value_(value) {}
  ReferenceSample Eval(double t) const override;

 private:
  JointVec value_;
};

class PiecewiseLinearReference final : public Reference {
 public:
  /// `times` strictly increasing, at least one knot; throws InputError otherwise.
  PiecewiseLinearReference(std::vector<double> times, std::vector<JointVec> values);
  ReferenceSample Eval(double t) const override;

 private:
  std::vector<double> times_;
  std::vector<JointVec> values_;
};

}  // namespace koopctl::sim
