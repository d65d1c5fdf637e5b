#pragma once
// A rigid 2-DoF manipulator written as the manipulator equation
//
//     M(q) q̈ + h(q, q̇) + G(q) + F(q̇) = sat(τ) + d
//
// with M the inertia matrix, h the Coriolis/centrifugal vector, G the gravity vector, F joint
// friction (viscous b q̇ plus Coulomb c·tanh(q̇ / v_s), smoothed so that adaptive integrators see
// a continuous right-hand side), τ the commanded joint torque, sat the optional symmetric torque
// limit, and d a torque disturbance. Subclasses give M, h and G; the dynamics are written once
// here (`Acceleration`).

#include <memory>
#include <optional>

#include "koopctl/core/schema.hpp"
#include "koopctl/core/types.hpp"

namespace koopctl::model {

struct FrictionParams {
  Vec2 viscous = Vec2::Zero();  ///< b_i [N·m·s/rad], >= 0
  Vec2 coulomb = Vec2::Zero();  ///< c_i [N·m], >= 0
  double smoothing_velocity = 1e-3;  ///< v_s [rad/s] of tanh(q̇ / v_s), > 0
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("viscous", &viscous, "viscous coefficient b per joint [N·m·s/rad]")
                 .In(Range::NonNegative()));
    a->Visit(schema::Nvp("coulomb", &coulomb, "Coulomb level c per joint [N·m]").In(Range::NonNegative()));
    a->Visit(schema::Nvp("smoothing_velocity", &smoothing_velocity, "v_s of tanh(dq / v_s) [rad/s]")
                 .In(Range::Positive()));
  }
};

/// M(q), h(q, q̇) and G(q) at one state (see ManipulatorPlant::Terms).
struct DynamicsTerms {
  Mat2 M;
  Vec2 h, G;
};

class ManipulatorPlant {
 public:
  virtual ~ManipulatorPlant() = default;

  virtual Mat2 MassMatrix(const Vec2& q) const = 0;
  /// Coriolis and centrifugal torques h(q, q̇) (the paper's N as a vector, PAPER_NOTES item 2).
  virtual Vec2 Bias(const Vec2& q, const Vec2& dq) const = 0;
  virtual Vec2 Gravity(const Vec2& q) const = 0;
  /// Kinetic plus potential energy [J], for conservation checks.
  virtual double Energy(const Vec2& q, const Vec2& dq) const = 0;
  virtual std::unique_ptr<ManipulatorPlant> Clone() const = 0;
  /// M, h and G together, bit-identical to the three calls above. The inner loop needs all three
  /// at every RK4 stage; an override can then share their trigonometry. The default calls them.
  virtual DynamicsTerms Terms(const Vec2& q, const Vec2& dq) const;

  Vec2 Friction(const Vec2& dq) const;
  /// Clamps each joint to ±torque_limit (identity without a limit).
  Vec2 Saturate(const Vec2& tau) const;
  /// q̈ = M⁻¹(sat(τ) + d - h - G - F).
  Vec2 Acceleration(const Vec2& q, const Vec2& dq, const Vec2& tau, const Vec2& d) const;
  /// Torque that produces acceleration `ddq`: M ddq + h + G + F (no saturation).
  Vec2 InverseDynamics(const Vec2& q, const Vec2& dq, const Vec2& ddq) const;

  const FrictionParams& friction() const { return friction_; }
  const std::optional<Vec2>& torque_limit() const { return torque_limit_; }
  void set_friction(const FrictionParams& friction);
  /// Per-joint limit > 0, or std::nullopt for none.
  void set_torque_limit(const std::optional<Vec2>& limit);

 private:
  FrictionParams friction_;
  std::optional<Vec2> torque_limit_;
};

}  // namespace koopctl::model
