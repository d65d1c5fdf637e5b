#include "koopctl/model/two_link_arm.hpp"

#include <cmath>

#include <Eigen/LU>

#include "koopctl/core/error.hpp"

namespace koopctl::model {

void TwoLinkArmParams::Validate(const std::string& where) const {
  const auto positive = [&](double v, const char* name) {
    KOOPCTL_THROW_UNLESS(std::isfinite(v) && v > 0,
                         where << "." << name << ": expected a finite value > 0, got " << v);
  };
  positive(m1, "m1");
  positive(m2, "m2");
  positive(l1, "l1");
  positive(l2, "l2");
  KOOPCTL_THROW_UNLESS(std::isfinite(g) && g >= 0,
                       where << ".g: expected a finite value >= 0, got " << g);
}

TwoLinkArm::TwoLinkArm(const TwoLinkArmParams& params) : params_(params) { params_.Validate(); }

namespace {

// The formulas of the file comment, written once on precomputed trigonometry so that the single
// calls and Terms() give the same bits.
Mat2 MassMatrixAt(const TwoLinkArmParams& p, double c2) {
  const double m22 = p.m2 * p.l2 * p.l2;
  const double m12 = m22 + p.m2 * p.l1 * p.l2 * c2;
  Mat2 M;
  M << (p.m1 + p.m2) * p.l1 * p.l1 + m22 + 2 * p.m2 * p.l1 * p.l2 * c2, m12, m12, m22;
  return M;
}

Vec2 BiasAt(const TwoLinkArmParams& p, double s2, const Vec2& dq) {
  const double a = p.m2 * p.l1 * p.l2 * s2;
  const double h1 = -a * (2 * dq[0] * dq[1] + dq[1] * dq[1]);
  const double h2 = p.coriolis == CoriolisForm::kLagrange ? a * dq[0] * dq[0]     // Lagrangian
                                                          : -a * dq[0] * dq[1];  // Appendix A
  return {h1, h2};
}

Vec2 GravityAt(const TwoLinkArmParams& p, double s1, double s12) {
  return {-(p.m1 + p.m2) * p.g * p.l1 * s1 - p.m2 * p.g * p.l2 * s12, -p.m2 * p.g * p.l2 * s12};
}

}  // namespace

Mat2 TwoLinkArm::MassMatrix2(const Vec2& q) const { return MassMatrixAt(params_, std::cos(q[1])); }

Vec2 TwoLinkArm::Bias2(const Vec2& q, const Vec2& dq) const { return BiasAt(params_, std::sin(q[1]), dq); }

Vec2 TwoLinkArm::Gravity2(const Vec2& q) const {
  return GravityAt(params_, std::sin(q[0]), std::sin(q[0] + q[1]));
}

Vec2 TwoLinkArm::Acceleration2(const Vec2& q, const Vec2& dq, const Vec2& tau, const Vec2& d) const {
  const double s2 = std::sin(q[1]), c2 = std::cos(q[1]);
  const Vec2 rhs = tau + d - BiasAt(params_, s2, dq) - GravityAt(params_, std::sin(q[0]), std::sin(q[0] + q[1])) -
                   Friction(dq);
  return MassMatrixAt(params_, c2).inverse() * rhs;
}

void TwoLinkArm::DoCompute(const JointVec& q, const JointVec& dq, PlantData* data) const {
  // sin and cos of q2 side by side: the compiler turns them into one sincos.
  const double s2 = std::sin(q[1]), c2 = std::cos(q[1]);
  data->M = MassMatrixAt(params_, c2);
  data->h = BiasAt(params_, s2, Vec2(dq[0], dq[1]));
  data->G = GravityAt(params_, std::sin(q[0]), std::sin(q[0] + q[1]));
}

void TwoLinkArm::DoSolveMass(PlantData* data, JointVec* rhs) const {
  const Mat2 M = data->M;
  const Vec2 r((*rhs)[0], (*rhs)[1]);
  *rhs = M.inverse() * r;
}

double TwoLinkArm::Energy(const JointVec& q, const JointVec& dq, PlantData*) const {
  const auto& p = params_;
  // Heights of the point masses above the shoulder, angles from the upward vertical.
  const double potential = (p.m1 + p.m2) * p.g * p.l1 * std::cos(q[0]) +
                           p.m2 * p.g * p.l2 * std::cos(q[0] + q[1]);
  const Vec2 v(dq[0], dq[1]);
  return 0.5 * v.dot(MassMatrix2(Vec2(q[0], q[1])) * v) + potential;
}

std::unique_ptr<ManipulatorPlant> TwoLinkArm::Clone() const {
  return std::make_unique<TwoLinkArm>(*this);
}

}  // namespace koopctl::model
