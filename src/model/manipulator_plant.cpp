#include "koopctl/model/manipulator_plant.hpp"

#include <cmath>

#include <Eigen/LU>

#include "koopctl/core/error.hpp"

namespace koopctl::model {

DynamicsTerms ManipulatorPlant::Terms(const Vec2& q, const Vec2& dq) const {
  return {MassMatrix(q), Bias(q, dq), Gravity(q)};
}

Vec2 ManipulatorPlant::Friction(const Vec2& dq) const {
  Vec2 f;
  for (int i = 0; i < 2; ++i) {
    f[i] = friction_.viscous[i] * dq[i];
    // Without Coulomb friction the tanh term is 0 · tanh(..) = 0: skip the libm call, which the
    // inner loop would otherwise pay 10 times per control step.
    if (friction_.coulomb[i] != 0) {
      f[i] += friction_.coulomb[i] * std::tanh(dq[i] / friction_.smoothing_velocity);
    }
  }
  return f;
}

Vec2 ManipulatorPlant::Saturate(const Vec2& tau) const {
  if (!torque_limit_) return tau;
  return tau.cwiseMax(-*torque_limit_).cwiseMin(*torque_limit_);
}

Vec2 ManipulatorPlant::Acceleration(const Vec2& q, const Vec2& dq, const Vec2& tau,
                                    const Vec2& d) const {
  const DynamicsTerms t = Terms(q, dq);
  const Vec2 rhs = Saturate(tau) + d - t.h - t.G - Friction(dq);
  // M is 2x2 symmetric positive definite: the closed-form inverse is exact and allocation-free.
  return t.M.inverse() * rhs;
}

Vec2 ManipulatorPlant::InverseDynamics(const Vec2& q, const Vec2& dq, const Vec2& ddq) const {
  const DynamicsTerms t = Terms(q, dq);
  return t.M * ddq + t.h + t.G + Friction(dq);
}

void ManipulatorPlant::set_friction(const FrictionParams& friction) {
  for (int i = 0; i < 2; ++i) {
    KOOPCTL_THROW_UNLESS(friction.viscous[i] >= 0 && std::isfinite(friction.viscous[i]),
                         "plant.friction.viscous[" << i << "]: expected a finite value >= 0, got "
                                                   << friction.viscous[i]);
    KOOPCTL_THROW_UNLESS(friction.coulomb[i] >= 0 && std::isfinite(friction.coulomb[i]),
                         "plant.friction.coulomb[" << i << "]: expected a finite value >= 0, got "
                                                   << friction.coulomb[i]);
  }
  KOOPCTL_THROW_UNLESS(friction.smoothing_velocity > 0,
                       "plant.friction.smoothing_velocity: expected a value > 0, got "
                           << friction.smoothing_velocity);
  friction_ = friction;
}

void ManipulatorPlant::set_torque_limit(const std::optional<Vec2>& limit) {
  if (limit) {
    for (int i = 0; i < 2; ++i) {
      KOOPCTL_THROW_UNLESS((*limit)[i] > 0, "plant.torque_limit[" << i
                                                << "]: expected a limit > 0 (or null), got "
                                                << (*limit)[i]);
    }
  }
  torque_limit_ = limit;
}

}  // namespace koopctl::model
