#pragma once
// The seed paper's two-link arm (Appendix A): point masses m1, m2 at the ends of massless links of
// lengths l1, l2, angles measured from the upward vertical (q = 0 is the unstable upright pose),
// so that G(q) = [-(m1+m2) g l1 sin q1 - m2 g l2 sin(q1+q2), -m2 g l2 sin(q1+q2)].
//
//   M(q) = [(m1+m2) l1² + m2 l2² + 2 m2 l1 l2 cos q2,  m2 l2² + m2 l1 l2 cos q2;
//           m2 l2² + m2 l1 l2 cos q2,                 m2 l2²]
//
// Coriolis/centrifugal vector h(q, q̇), with a = m2 l1 l2 sin q2:
//   lagrange (default): h = [-a (2 q̇1 q̇2 + q̇2²),  a q̇1²]   — from the Lagrangian; conserves energy.
//   paper:              h = [-a (2 q̇1 q̇2 + q̇2²), -a q̇1 q̇2]  — Appendix A's second row as printed;
//                       it does not conserve energy (docs/paper_notes.md item 1), kept for reproduction.

#include <string>

#include "koopctl/core/schema.hpp"
#include "koopctl/model/manipulator_plant.hpp"

namespace koopctl::model {

enum class CoriolisForm { kLagrange, kPaper };
inline std::span<const schema::Choice<CoriolisForm>> Choices(CoriolisForm) {
  static constexpr schema::Choice<CoriolisForm> kNames[] = {{CoriolisForm::kLagrange, "lagrange"},
                                                            {CoriolisForm::kPaper, "paper"}};
  return kNames;
}

struct TwoLinkArmParams {
  double m1 = 1.0, m2 = 1.0;  ///< [kg], > 0
  double l1 = 1.0, l2 = 1.0;  ///< [m], > 0
  double g = 9.81;            ///< [m/s²], >= 0
  CoriolisForm coriolis = CoriolisForm::kLagrange;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("m1", &m1, "mass of link 1 [kg]").In(Range::Positive()));
    a->Visit(schema::Nvp("m2", &m2, "mass of link 2 [kg]").In(Range::Positive()));
    a->Visit(schema::Nvp("l1", &l1, "length of link 1 [m]").In(Range::Positive()));
    a->Visit(schema::Nvp("l2", &l2, "length of link 2 [m]").In(Range::Positive()));
    a->Visit(schema::Nvp("g", &g, "gravitational acceleration [m/s²]").In(Range::NonNegative()));
    a->Visit(schema::Nvp("coriolis", &coriolis,
                         "Coriolis/centrifugal vector: the Lagrangian one or the paper's printed one"));
  }
  /// Throws InputError naming the field (prefixed by `where`) and the bad value.
  void Validate(const std::string& where = "plant") const;
};

class TwoLinkArm final : public ManipulatorPlant {
 public:
  /// Throws InputError if `params` is invalid.
  explicit TwoLinkArm(const TwoLinkArmParams& params = {});

  int num_joints() const override { return 2; }
  std::string description() const override { return "two_link_arm"; }
  std::unique_ptr<ManipulatorPlant> Clone() const override;
  using ManipulatorPlant::Energy;
  double Energy(const JointVec& q, const JointVec& dq, PlantData* data) const override;

  /// The closed forms on fixed 2-vectors: one sincos(q2), sin(q1), sin(q1 + q2) for all three.
  Mat2 MassMatrix2(const Vec2& q) const;
  Vec2 Bias2(const Vec2& q, const Vec2& dq) const;
  Vec2 Gravity2(const Vec2& q) const;
  /// q̈ = M⁻¹(τ + d - h - G - F) for a torque τ already saturated: the simulator's 2-joint kernel
  /// (sim/simulation.cpp). The same operations as Acceleration(), so the same bits.
  Vec2 Acceleration2(const Vec2& q, const Vec2& dq, const Vec2& tau, const Vec2& d) const;

  const TwoLinkArmParams& params() const { return params_; }

 protected:
  void DoCompute(const JointVec& q, const JointVec& dq, PlantData* data) const override;
  /// M is 2x2 symmetric positive definite: the closed-form inverse is exact and cheaper than a
  /// factorization (and gives the bits the paper's runs were recorded with).
  void DoSolveMass(PlantData* data, JointVec* rhs) const override;

 private:
  TwoLinkArmParams params_;
};

}  // namespace koopctl::model
