#pragma once
// A rigid N-joint manipulator written as the manipulator equation
//
//     M(q) q̈ + h(q, q̇) + G(q) + F(q̇) = sat(τ) + d
//
// with M the inertia matrix (N x N, symmetric positive definite), h = C(q, q̇) q̇ the Coriolis and
// centrifugal vector, G the gravity vector, F joint friction (viscous b q̇ plus Coulomb
// c·tanh(q̇ / v_s), smoothed so that adaptive integrators see a continuous right-hand side), τ the
// commanded joint torque, sat the optional symmetric torque limit, and d a torque disturbance.
//
// Model apart from data (as crocoddyl's createData()): a plant is const once built and is shared,
// read-only, by every run and thread. Everything a computation writes lives in a PlantData made by
// CreateData(), one per run (per thread): M, h, G, the factorization of M and, for URDF plants,
// KDL's chain and solvers, whose buffers are mutable. Subclasses fill M, h and G (DoCompute); the
// dynamics are written once here (Acceleration). Vectors are N long (core/types.hpp).

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "koopctl/core/schema.hpp"
#include "koopctl/core/types.hpp"

namespace koopctl::model {

struct FrictionParams {
  JointVec viscous = JointVec::Zero(1);  ///< b_i [N·m·s/rad], >= 0 (one value: every joint)
  JointVec coulomb = JointVec::Zero(1);  ///< c_i [N·m], >= 0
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

/// A plant's per-run working data. Plants that need more (KDL solvers) derive from it.
struct PlantData {
  virtual ~PlantData() = default;
  JointMat M;     ///< inertia matrix M(q)
  JointVec h, G;  ///< Coriolis/centrifugal h(q, q̇) = C(q, q̇) q̇, gravity G(q)
  Eigen::LLT<JointMat> llt;  ///< M's Cholesky factorization (general plants' solve)
};

class ManipulatorPlant {
 public:
  virtual ~ManipulatorPlant() = default;

  /// N, fixed at construction (1..kMaxJoints).
  virtual int num_joints() const = 0;
  /// One name per joint (a URDF's joint names; "q1".."qN" where the plant has none).
  virtual std::vector<std::string> joint_names() const;
  /// What the plant is, for messages ("two_link_arm", "puma560.urdf").
  virtual std::string description() const = 0;
  /// Working data sized for this plant. Allocates; call once per run, not per step.
  virtual std::unique_ptr<PlantData> CreateData() const;
  virtual std::unique_ptr<ManipulatorPlant> Clone() const = 0;
  /// What loading the plant found questionable but not wrong (a URDF body that violates the
  /// triangle inequality), one line each; reports carry them and the CLI prints them.
  virtual std::vector<std::string> warnings() const { return {}; }

  /// Fills data->M, data->h and data->G at (q, q̇).
  void Compute(const JointVec& q, const JointVec& dq, PlantData* data) const { DoCompute(q, dq, data); }
  /// Fills data->M, and data->h and data->G such that only their sum h + G is meant: a plant may put
  /// all of it in h and set G = 0. That is the forward dynamics' need, which a URDF plant meets
  /// with one recursion fewer.
  void ComputeBias(const JointVec& q, const JointVec& dq, PlantData* data) const { DoComputeBias(q, dq, data); }
  /// Kinetic plus potential energy [J], for conservation checks.
  virtual double Energy(const JointVec& q, const JointVec& dq, PlantData* data) const = 0;

  /// F(q̇) on N-vectors of any type (the 2-link arm's fixed Vec2 too).
  template <class Vec>
  Vec Friction(const Vec& dq) const;
  /// Clamps each joint to ±torque_limit (identity without a limit).
  JointVec Saturate(const JointVec& tau) const;
  /// q̈ = M⁻¹(sat(τ) + d - h - G - F), through `data` (no allocation).
  JointVec Acceleration(const JointVec& q, const JointVec& dq, const JointVec& tau, const JointVec& d,
                        PlantData* data) const;
  /// Torque that produces acceleration `ddq`: M ddq + h + G + F (no saturation).
  JointVec InverseDynamics(const JointVec& q, const JointVec& dq, const JointVec& ddq, PlantData* data) const;
  /// Overwrites `rhs` with M⁻¹ rhs, M being data->M as last computed (no allocation).
  void SolveMass(PlantData* data, JointVec* rhs) const { DoSolveMass(data, rhs); }

  /// Convenience forms that make their own data (they allocate: tests and one-off uses only).
  JointMat MassMatrix(const JointVec& q) const;
  JointVec Bias(const JointVec& q, const JointVec& dq) const;
  JointVec Gravity(const JointVec& q) const;
  double Energy(const JointVec& q, const JointVec& dq) const;
  JointVec Acceleration(const JointVec& q, const JointVec& dq, const JointVec& tau, const JointVec& d) const;
  JointVec InverseDynamics(const JointVec& q, const JointVec& dq, const JointVec& ddq) const;

  const FrictionParams& friction() const { return friction_; }
  const std::optional<JointVec>& torque_limit() const { return torque_limit_; }
  /// One value per joint, or one value for every joint; throws InputError naming plant.friction.*.
  void set_friction(const FrictionParams& friction);
  /// Per-joint limit > 0 (N values or one for all), or std::nullopt for none.
  void set_torque_limit(const std::optional<JointVec>& limit);

 protected:
  virtual void DoCompute(const JointVec& q, const JointVec& dq, PlantData* data) const = 0;
  /// Default: DoCompute.
  virtual void DoComputeBias(const JointVec& q, const JointVec& dq, PlantData* data) const;
  /// Default: Cholesky of data->M (M is symmetric positive definite), then the solve.
  virtual void DoSolveMass(PlantData* data, JointVec* rhs) const;

 private:
  FrictionParams friction_;
  std::optional<JointVec> torque_limit_;
};

template <class Vec>
Vec ManipulatorPlant::Friction(const Vec& dq) const {
  // Frictionless until set_friction (which sizes the coefficients to the joint count).
  if (friction_.viscous.size() != dq.size()) return Vec::Zero(dq.size());
  Vec f(dq.size());
  for (int i = 0; i < dq.size(); ++i) {
    f[i] = friction_.viscous[i] * dq[i];
    // Without Coulomb friction the tanh term is 0 · tanh(..) = 0: skip the libm call, which the
    // inner loop would otherwise pay 10 times per control step.
    if (friction_.coulomb[i] != 0) {
      f[i] += friction_.coulomb[i] * std::tanh(dq[i] / friction_.smoothing_velocity);
    }
  }
  return f;
}

/// A shared plant with data of its own, for a controller's nominal model: copying it (a
/// controller's Clone()) makes new data instead of sharing the old, so that clones can run on
/// other threads.
class PlantWorkspace {
 public:
  PlantWorkspace() = default;
  explicit PlantWorkspace(std::shared_ptr<const ManipulatorPlant> plant)
      : plant_(std::move(plant)), data_(plant_ ? plant_->CreateData() : nullptr) {}
  PlantWorkspace(const PlantWorkspace& other) : PlantWorkspace(other.plant_) {}
  PlantWorkspace& operator=(const PlantWorkspace& other) {
    if (this != &other) {
      plant_ = other.plant_;
      data_ = plant_ ? plant_->CreateData() : nullptr;
    }
    return *this;
  }
  PlantWorkspace(PlantWorkspace&&) noexcept = default;
  PlantWorkspace& operator=(PlantWorkspace&&) noexcept = default;

  explicit operator bool() const { return plant_ != nullptr; }
  const ManipulatorPlant& plant() const { return *plant_; }
  const std::shared_ptr<const ManipulatorPlant>& shared() const { return plant_; }
  PlantData* data() const { return data_.get(); }

 private:
  std::shared_ptr<const ManipulatorPlant> plant_;
  std::unique_ptr<PlantData> data_;
};

}  // namespace koopctl::model
