#include "koopctl/model/urdf_plant.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <console_bridge/console.h>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <urdf_parser/urdf_parser.h>

#include "koopctl/core/error.hpp"

namespace koopctl::model {

struct UrdfPlant::Impl {
  std::string path;         ///< the file as resolved, for messages
  std::string description;  ///< its file name
  KDL::Chain chain;         ///< base_link to tip_link; segment i is link i's body
  KDL::Vector gravity;      ///< the acceleration of gravity in the base frame
  std::vector<std::string> joint_names;  ///< the moving joints, base to tip
  JointVec effort;                       ///< each moving joint's <limit effort>, 0 if none
  std::vector<std::string> warnings;
};

namespace {

// The per-run data: its own chain (KDL solvers hold a reference to one, and KDL::Joint caches its
// last pose in mutable members) and solvers, and every buffer a call needs, sized once here.
struct UrdfData final : PlantData {
  UrdfData(const KDL::Chain& c, const KDL::Vector& gravity)
      : chain(c),
        dyn(chain, gravity),
        rne(chain, gravity),
        n(static_cast<int>(chain.getNrOfJoints())),
        q(n), dq(n), zero(n), tau(n), H(n),
        f_ext(chain.getNrOfSegments(), KDL::Wrench::Zero()) {}
  KDL::Chain chain;
  KDL::ChainDynParam dyn;
  KDL::ChainIdSolver_RNE rne;
  int n;
  KDL::JntArray q, dq, zero, tau;
  KDL::JntSpaceInertiaMatrix H;
  KDL::Wrenches f_ext;

  void Load(const JointVec& q_in, const JointVec& dq_in) {
    q.data = q_in;
    dq.data = dq_in;
  }
};

UrdfData& Cast(PlantData* data) {
  // Only UrdfPlant::CreateData makes the data a UrdfPlant computes with.
  auto* urdf = dynamic_cast<UrdfData*>(data);
  KOOPCTL_DEMAND(urdf != nullptr);
  return *urdf;
}

// Collects urdfdom's console_bridge messages (it logs parse errors instead of returning them), so
// that a malformed file is one InputError line and nothing on stderr.
class CaptureLog final : public console_bridge::OutputHandler {
 public:
  CaptureLog() { console_bridge::useOutputHandler(this); }
  ~CaptureLog() override { console_bridge::restorePreviousOutputHandler(); }
  CaptureLog(const CaptureLog&) = delete;
  CaptureLog& operator=(const CaptureLog&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error_.empty()) first_error_ = text;
  }
  const std::string& first_error() const { return first_error_; }

 private:
  std::string first_error_;
};

urdf::ModelInterfaceSharedPtr Parse(const std::string& path) {
  std::ifstream in(path);
  KOOPCTL_THROW_UNLESS(in, path << ": cannot open the URDF file");
  std::stringstream text;
  text << in.rdbuf();
  // console_bridge's handler is process-wide: one capture at a time.
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  CaptureLog log;
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text.str());
  std::string reason = log.first_error();
  std::replace(reason.begin(), reason.end(), '\n', ' ');
  KOOPCTL_THROW_UNLESS(model, path << ": not a valid URDF (urdfdom: "
                                   << (reason.empty() ? "no reason given" : reason) << ")");
  return model;
}

KDL::Vector ToKdl(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }
KDL::Rotation ToKdl(const urdf::Rotation& r) { return KDL::Rotation::Quaternion(r.x, r.y, r.z, r.w); }
KDL::Frame ToKdl(const urdf::Pose& p) { return {ToKdl(p.rotation), ToKdl(p.position)}; }

// Refuses a negative mass or a tensor with a negative principal moment; warns (one line in
// `warnings`) when the principal moments violate the triangle inequality I1 <= I2 + I3, which no
// real body does but published parameter sets (the PUMA 560's) sometimes do. `who` names the body
// ("FILE: link 'l1'" or "plant.payload").
void CheckBody(const std::string& who, double mass, const Eigen::Matrix3d& I, std::vector<std::string>* warnings) {
  KOOPCTL_THROW_UNLESS(std::isfinite(mass) && mass >= 0, who << ": expected a mass >= 0, got " << mass);
  KOOPCTL_THROW_UNLESS(I.allFinite(), who << ": inertia has a non-finite entry");
  const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  // Round-off of the eigensolver is a few ε·|I|; a clearly negative moment is an input error.
  const double tol = 1e-12 * std::max(1.0, moments.cwiseAbs().maxCoeff());
  KOOPCTL_THROW_UNLESS(moments.minCoeff() >= -tol, who << ": inertia is not positive semi-definite (principal moments "
                                                       << moments[0] << ", " << moments[1] << ", " << moments[2] << ")");
  if (moments[2] > moments[0] + moments[1] + tol) {
    std::ostringstream w;
    w << who << ": principal moments " << moments[0] << ", " << moments[1] << ", " << moments[2]
      << " violate the triangle inequality (no rigid body has them)";
    warnings->push_back(w.str());
  }
}

Eigen::Matrix3d Tensor(const urdf::Inertial& in) {
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  return I;
}

Eigen::Matrix3d Tensor(const PayloadSpec& p) {
  const auto& v = p.inertia;  // ixx iyy izz ixy ixz iyz
  Eigen::Matrix3d I;
  I << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
  return I;
}

// KDL wants the tensor about the COM but in the link frame: R I Rᵀ, R the inertial origin's
// rotation; c is the inertial origin's position.
KDL::RigidBodyInertia ToKdl(const urdf::Inertial& in) {
  const KDL::Rotation R = ToKdl(in.origin.rotation);
  Eigen::Matrix3d Rm;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Rm(r, c) = R(r, c);
  const Eigen::Matrix3d Il = Rm * Tensor(in) * Rm.transpose();
  return KDL::RigidBodyInertia(in.mass, ToKdl(in.origin.position),
                               KDL::RotationalInertia(Il(0, 0), Il(1, 1), Il(2, 2), Il(0, 1), Il(0, 2), Il(1, 2)));
}

KDL::RigidBodyInertia ToKdl(const PayloadSpec& p) {
  const auto& I = p.inertia;  // ixx iyy izz ixy ixz iyz
  return KDL::RigidBodyInertia(p.mass, KDL::Vector(p.com[0], p.com[1], p.com[2]),
                               KDL::RotationalInertia(I[0], I[1], I[2], I[3], I[4], I[5]));
}

// The joint as kdl_parser makes it: origin and axis in the parent link's frame, the segment's tip
// at the joint origin (KDL's Segment re-expresses it against the joint's zero pose).
KDL::Joint ToKdl(const std::string& path, const urdf::Joint& j) {
  const KDL::Frame F = ToKdl(j.parent_to_joint_origin_transform);
  const KDL::Vector axis = F.M * ToKdl(j.axis);
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      return {j.name, F.p, axis, KDL::Joint::RotAxis};
    case urdf::Joint::PRISMATIC:
      return {j.name, F.p, axis, KDL::Joint::TransAxis};
    case urdf::Joint::FIXED:
      return KDL::Joint(j.name, KDL::Joint::None);
    default:
      KOOPCTL_THROW(path << ": joint '" << j.name
                         << "': floating and planar joints are not supported in a fixed-base serial chain");
  }
}

// The links from tip up to (not including) base, returned base to tip.
std::vector<urdf::LinkConstSharedPtr> LinksBelow(const std::string& path, const urdf::ModelInterface& model,
                                                 const UrdfSpec& spec) {
  KOOPCTL_THROW_UNLESS(model.getLink(spec.base_link), path << ": no link '" << spec.base_link << "' (plant.base_link)");
  KOOPCTL_THROW_UNLESS(model.getLink(spec.tip_link), path << ": no link '" << spec.tip_link << "' (plant.tip_link)");
  std::vector<urdf::LinkConstSharedPtr> links;
  for (urdf::LinkConstSharedPtr link = model.getLink(spec.tip_link); link->name != spec.base_link;
       link = link->getParent()) {
    KOOPCTL_THROW_UNLESS(link->getParent(), path << ": link '" << spec.tip_link << "' is not below link '"
                                                 << spec.base_link << "'");
    links.push_back(link);
  }
  KOOPCTL_THROW_UNLESS(!links.empty(), path << ": base_link and tip_link are the same link '" << spec.base_link << "'");
  std::reverse(links.begin(), links.end());
  return links;
}

void BuildChain(const urdf::ModelInterface& model, const UrdfSpec& spec, UrdfPlant::Impl* impl) {
  const std::string& path = impl->path;
  std::vector<double> effort;
  for (const auto& link : LinksBelow(path, model, spec)) {
    const urdf::Joint& j = *link->parent_joint;
    KDL::Joint joint = ToKdl(path, j);
    KDL::RigidBodyInertia inertia = KDL::RigidBodyInertia::Zero();
    if (link->inertial) {
      CheckBody(path + ": link '" + link->name + "'", link->inertial->mass, Tensor(*link->inertial), &impl->warnings);
      inertia = ToKdl(*link->inertial);
    }
    if (joint.getType() != KDL::Joint::None) {
      impl->joint_names.push_back(j.name);
      effort.push_back(j.limits ? j.limits->effort : 0.0);
    }
    impl->chain.addSegment(KDL::Segment(link->name, joint, ToKdl(j.parent_to_joint_origin_transform), inertia));
  }
  const int n = static_cast<int>(impl->joint_names.size());
  KOOPCTL_THROW_UNLESS(n >= 1, path << ": no revolute, continuous or prismatic joint between '" << spec.base_link
                                    << "' and '" << spec.tip_link << "'");
  KOOPCTL_THROW_UNLESS(n <= kMaxJoints, path << ": " << n << " moving joints between '" << spec.base_link << "' and '"
                                             << spec.tip_link << "', at most " << kMaxJoints << " are supported");
  impl->effort = Eigen::Map<const Eigen::VectorXd>(effort.data(), n);
}

// The armature is each KDL joint's inertia: KDL 1.5.1 adds it to M's diagonal (JntToMass) and
// armature·q̈ to the RNE torque, so M, the inverse dynamics and the energy ½ q̇ᵀ M q̇ agree
// (tests/model/urdf_plant_test.cpp checks that). Joints are immutable: the chain is rebuilt.
void SetArmature(const JointVec& armature, KDL::Chain* chain) {
  KDL::Chain out;
  int k = 0;
  for (const KDL::Segment& s : chain->segments) {
    const KDL::Joint& j = s.getJoint();
    if (j.getType() == KDL::Joint::None) {
      out.addSegment(s);
      continue;
    }
    KDL::Joint with(j.getName(), j.JointOrigin(), j.JointAxis(), j.getType(), 1, 0, armature[k++]);
    out.addSegment(KDL::Segment(s.getName(), with, s.getFrameToTip(), s.getInertia()));
  }
  *chain = out;
}

// Lumps the payload into the tip segment's body (its inertia is expressed in the tip link frame).
void AddPayload(const PayloadSpec& payload, KDL::Chain* chain, std::vector<std::string>* warnings) {
  payload.Validate("plant.payload");
  CheckBody("plant.payload", payload.mass, Tensor(payload), warnings);
  KDL::Segment& tip = chain->segments.back();
  tip.setInertia(tip.getInertia() + ToKdl(payload));
}

}  // namespace

namespace internal {
// The chain a plant computes with, for the benchmark against bare KDL (tests/bench/urdf_bench.cpp)
// and KDL-level tests. Declared where it is used, so that no public header names a KDL type.
struct UrdfPlantAccess {
  static const KDL::Chain& Chain(const UrdfPlant& plant) { return plant.impl_->chain; }
};
const KDL::Chain& KdlChain(const UrdfPlant& plant);
const KDL::Chain& KdlChain(const UrdfPlant& plant) { return UrdfPlantAccess::Chain(plant); }
}  // namespace internal

std::unique_ptr<UrdfPlant> UrdfPlant::Load(const UrdfSpec& spec, const std::filesystem::path& base_dir) {
  spec.Validate("plant");
  auto impl = std::make_shared<Impl>();
  impl->path = (base_dir / spec.file).lexically_normal().string();
  impl->description = std::filesystem::path(spec.file).filename().string();
  impl->gravity = KDL::Vector(spec.gravity[0], spec.gravity[1], spec.gravity[2]);
  const urdf::ModelInterfaceSharedPtr model = Parse(impl->path);
  BuildChain(*model, spec, impl.get());
  const int n = static_cast<int>(impl->joint_names.size());
  if (spec.armature) {
    JointVec armature = *spec.armature;
    schema::ResolveJoints(&armature, n, "plant.armature", impl->description);
    for (int i = 0; i < n; ++i) {
      KOOPCTL_THROW_UNLESS(std::isfinite(armature[i]) && armature[i] >= 0,
                           "plant.armature[" << i << "]: expected a value >= 0, got " << armature[i]);
    }
    SetArmature(armature, &impl->chain);
  }
  if (spec.payload) AddPayload(*spec.payload, &impl->chain, &impl->warnings);
  std::unique_ptr<UrdfPlant> plant(new UrdfPlant(impl));
  if (spec.friction) plant->set_friction(*spec.friction);
  if (spec.torque_limit.from_urdf) {
    for (int i = 0; i < n; ++i) {
      KOOPCTL_THROW_UNLESS(impl->effort[i] > 0, impl->path << ": joint '" << impl->joint_names[i]
                                                           << "': plant.torque_limit is \"urdf\" but the joint has no "
                                                              "<limit effort> > 0");
    }
    plant->set_torque_limit(impl->effort);
  } else {
    plant->set_torque_limit(spec.torque_limit.value);
  }
  return plant;
}

UrdfPlant::UrdfPlant(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

int UrdfPlant::num_joints() const { return static_cast<int>(impl_->joint_names.size()); }
std::vector<std::string> UrdfPlant::joint_names() const { return impl_->joint_names; }
std::string UrdfPlant::description() const { return impl_->description; }
std::vector<std::string> UrdfPlant::warnings() const { return impl_->warnings; }
JointVec UrdfPlant::effort_limits() const { return impl_->effort; }

std::unique_ptr<ManipulatorPlant> UrdfPlant::Clone() const { return std::unique_ptr<UrdfPlant>(new UrdfPlant(*this)); }

std::unique_ptr<PlantData> UrdfPlant::CreateData() const {
  auto data = std::make_unique<UrdfData>(impl_->chain, impl_->gravity);
  const int n = num_joints();
  data->M = JointMat::Zero(n, n);
  data->h = data->G = JointVec::Zero(n);
  return data;  // the LLT's storage is fixed-maximum: it needs no sizing
}

void UrdfPlant::DoCompute(const JointVec& q, const JointVec& dq, PlantData* data) const {
  UrdfData& d = Cast(data);
  d.Load(q, dq);
  d.dyn.JntToMass(d.q, d.H);
  d.dyn.JntToCoriolis(d.q, d.dq, d.tau);
  d.M = d.H.data;
  d.h = d.tau.data;
  d.dyn.JntToGravity(d.q, d.tau);
  d.G = d.tau.data;
}

void UrdfPlant::DoComputeBias(const JointVec& q, const JointVec& dq, PlantData* data) const {
  UrdfData& d = Cast(data);
  d.Load(q, dq);
  d.dyn.JntToMass(d.q, d.H);
  // One Newton–Euler pass at q̈ = 0 with gravity: C(q, q̇) q̇ + G(q).
  d.rne.CartToJnt(d.q, d.dq, d.zero, d.f_ext, d.tau);
  d.M = d.H.data;
  d.h = d.tau.data;
  d.G.setZero();
}

double UrdfPlant::Energy(const JointVec& q, const JointVec& dq, PlantData* data) const {
  UrdfData& d = Cast(data);
  d.Load(q, dq);
  d.dyn.JntToMass(d.q, d.H);
  d.M = d.H.data;
  const double kinetic = 0.5 * dq.dot(d.M * dq);
  // V = -Σ m_i g·p_i, p_i segment i's COM in the base frame (forward kinematics down the chain).
  double potential = 0;
  KDL::Frame T = KDL::Frame::Identity();
  unsigned k = 0;
  for (const KDL::Segment& s : d.chain.segments) {
    T = T * s.pose(s.getJoint().getType() == KDL::Joint::None ? 0.0 : d.q(k++));
    const KDL::RigidBodyInertia& I = s.getInertia();
    potential -= I.getMass() * KDL::dot(impl_->gravity, T * I.getCOG());
  }
  return kinetic + potential;
}

}  // namespace koopctl::model
