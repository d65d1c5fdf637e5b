#include "koopctl/model/manipulator_plant.hpp"

#include <cmath>

#include "koopctl/core/error.hpp"

namespace koopctl::model {

std::vector<std::string> ManipulatorPlant::joint_names() const {
  std::vector<std::string> names;
  for (int i = 1; i <= num_joints(); ++i) names.push_back("q" + std::to_string(i));
  return names;
}

std::unique_ptr<PlantData> ManipulatorPlant::CreateData() const {
  auto data = std::make_unique<PlantData>();
  const int n = num_joints();
  data->M = JointMat::Zero(n, n);
  data->h = data->G = JointVec::Zero(n);
  return data;
}

void ManipulatorPlant::DoComputeBias(const JointVec& q, const JointVec& dq, PlantData* data) const {
  DoCompute(q, dq, data);
}

void ManipulatorPlant::DoSolveMass(PlantData* data, JointVec* rhs) const {
  data->llt.compute(data->M);
  data->llt.solveInPlace(*rhs);
}

JointVec ManipulatorPlant::Saturate(const JointVec& tau) const {
  if (!torque_limit_) return tau;
  return tau.cwiseMax(-*torque_limit_).cwiseMin(*torque_limit_);
}

JointVec ManipulatorPlant::Acceleration(const JointVec& q, const JointVec& dq, const JointVec& tau,
                                        const JointVec& d, PlantData* data) const {
  DoComputeBias(q, dq, data);
  JointVec rhs = Saturate(tau) + d - data->h - data->G - Friction(dq);
  DoSolveMass(data, &rhs);
  return rhs;
}

JointVec ManipulatorPlant::InverseDynamics(const JointVec& q, const JointVec& dq, const JointVec& ddq,
                                           PlantData* data) const {
  DoCompute(q, dq, data);
  return data->M.lazyProduct(ddq) + data->h + data->G + Friction(dq);
}

JointMat ManipulatorPlant::MassMatrix(const JointVec& q) const {
  auto data = CreateData();
  DoCompute(q, JointVec::Zero(q.size()), data.get());
  return data->M;
}

JointVec ManipulatorPlant::Bias(const JointVec& q, const JointVec& dq) const {
  auto data = CreateData();
  DoCompute(q, dq, data.get());
  return data->h;
}

JointVec ManipulatorPlant::Gravity(const JointVec& q) const {
  auto data = CreateData();
  DoCompute(q, JointVec::Zero(q.size()), data.get());
  return data->G;
}

double ManipulatorPlant::Energy(const JointVec& q, const JointVec& dq) const {
  auto data = CreateData();
  return Energy(q, dq, data.get());
}

JointVec ManipulatorPlant::Acceleration(const JointVec& q, const JointVec& dq, const JointVec& tau,
                                        const JointVec& d) const {
  auto data = CreateData();
  return Acceleration(q, dq, tau, d, data.get());
}

JointVec ManipulatorPlant::InverseDynamics(const JointVec& q, const JointVec& dq, const JointVec& ddq) const {
  auto data = CreateData();
  return InverseDynamics(q, dq, ddq, data.get());
}

void ManipulatorPlant::set_friction(const FrictionParams& friction) {
  FrictionParams resolved = friction;
  schema::ResolveJoints(&resolved.viscous, num_joints(), "plant.friction.viscous", description());
  schema::ResolveJoints(&resolved.coulomb, num_joints(), "plant.friction.coulomb", description());
  for (int i = 0; i < num_joints(); ++i) {
    KOOPCTL_THROW_UNLESS(resolved.viscous[i] >= 0 && std::isfinite(resolved.viscous[i]),
                         "plant.friction.viscous[" << i << "]: expected a finite value >= 0, got "
                                                   << resolved.viscous[i]);
    KOOPCTL_THROW_UNLESS(resolved.coulomb[i] >= 0 && std::isfinite(resolved.coulomb[i]),
                         "plant.friction.coulomb[" << i << "]: expected a finite value >= 0, got "
                                                   << resolved.coulomb[i]);
  }
  KOOPCTL_THROW_UNLESS(friction.smoothing_velocity > 0,
                       "plant.friction.smoothing_velocity: expected a value > 0, got "
                           << friction.smoothing_velocity);
  friction_ = resolved;
}

void ManipulatorPlant::set_torque_limit(const std::optional<JointVec>& limit) {
  if (!limit) {
    torque_limit_.reset();
    return;
  }
  JointVec resolved = *limit;
  schema::ResolveJoints(&resolved, num_joints(), "plant.torque_limit", description());
  for (int i = 0; i < num_joints(); ++i) {
    KOOPCTL_THROW_UNLESS(resolved[i] > 0, "plant.torque_limit[" << i
                                              << "]: expected a limit > 0 (or null), got " << resolved[i]);
  }
  torque_limit_ = resolved;
}

}  // namespace koopctl::model
