#pragma once
// A fixed-base serial chain read from a URDF file, its dynamics computed by orocos KDL.
//
// urdfdom parses the file; koopctl converts the links between base_link and tip_link into a
// KDL::Chain itself (Debian's kdl_parser pulls in ROS). Per joint: revolute, continuous and
// prismatic joints move; fixed joints stay in the chain as fixed segments. Each link's
// <inertial> (mass, origin, inertia tensor in the inertial frame) becomes a KDL
// RigidBodyInertia about the link frame's origin: KDL wants the tensor about the COM expressed
// in the link frame, so the URDF tensor is rotated by the inertial rpy first. The armature (rotor
// inertia reflected through the gear, which URDF cannot carry) is each KDL joint's inertia. A
// payload is one more rigid body lumped into the tip link.
//
// Physics urdfdom does not check is checked here: a negative mass or an inertia tensor that is not
// positive semi-definite is refused; a tensor that violates the triangle inequality is a warning
// (the published PUMA 560 values violate it).
//
// KDL is private to the library: this header names none of its types. The chain is shared
// read-only; every PlantData owns its own copy of the chain and its solvers (KDL solvers keep a
// reference to a chain and mutable buffers, and KDL::Joint caches its pose in mutable members).

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "koopctl/model/manipulator_plant.hpp"
#include "koopctl/model/plant_config.hpp"

namespace koopctl::model {

namespace internal {
/// Reads a plant's KDL chain for the benchmark against bare KDL; defined in urdf_plant.cpp.
struct UrdfPlantAccess;
}  // namespace internal

class UrdfPlant final : public ManipulatorPlant {
 public:
  /// Reads spec.file (relative to base_dir) and builds the chain. Throws InputError naming the file
  /// and the link or joint: missing file, malformed XML, unknown base or tip link, a tip not below
  /// the base, a floating or planar joint in the chain, a negative mass, a non-PSD inertia, more
  /// than kMaxJoints moving joints, per-joint arrays (armature, friction, torque limit) of the
  /// wrong length.
  static std::unique_ptr<UrdfPlant> Load(const UrdfSpec& spec, const std::filesystem::path& base_dir);

  int num_joints() const override;
  std::vector<std::string> joint_names() const override;
  /// The URDF file's name, e.g. "puma560.urdf".
  std::string description() const override;
  std::unique_ptr<PlantData> CreateData() const override;
  std::unique_ptr<ManipulatorPlant> Clone() const override;
  using ManipulatorPlant::Energy;
  double Energy(const JointVec& q, const JointVec& dq, PlantData* data) const override;

  /// Warnings found while loading (the triangle inequality), one line each.
  std::vector<std::string> warnings() const override;
  /// Each moving joint's <limit effort> [N·m] (0 where the file gives none).
  JointVec effort_limits() const;

  struct Impl;

 protected:
  void DoCompute(const JointVec& q, const JointVec& dq, PlantData* data) const override;
  /// One recursion fewer than DoCompute: M by the composite-rigid-body algorithm and h + G by one
  /// Newton–Euler pass (put in h; G = 0).
  void DoComputeBias(const JointVec& q, const JointVec& dq, PlantData* data) const override;

 private:
  friend struct internal::UrdfPlantAccess;
  explicit UrdfPlant(std::shared_ptr<const Impl> impl);
  std::shared_ptr<const Impl> impl_;
};

}  // namespace koopctl::model
