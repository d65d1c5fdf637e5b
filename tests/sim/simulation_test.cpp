#include "koopctl/sim/simulation.hpp"

#include <gtest/gtest.h>

#include "koopctl/control/controllers/zero_torque.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/model/linear_plant.hpp"
#include "koopctl/model/two_link_arm.hpp"

namespace koopctl::sim {
namespace {

// A controller with a constant torque, to check the zero-order hold and the sample grid.
class ConstantTorque final : public control::Controller {
 public:
  explicit ConstantTorque(Vec2 tau) : tau_(tau) {}
  JointVec Compute(const control::ControlInput& in) override {
    times.push_back(in.t);
    return tau_;
  }
  void Reset() override { times.clear(); }
  std::unique_ptr<Controller> Clone() const override { return std::make_unique<ConstantTorque>(*this); }
  std::string type() const override { return "constant"; }
  std::vector<double> times;

 private:
  Vec2 tau_;
};

TEST(SimulationTest, SamplesTheControllerOnTheGridIncludingTheFinalTime) {
  const model::TwoLinkArm arm;
  ConstantTorque c(Vec2::Zero());
  SimOptions o;
  o.t_final = 0.3;
  o.control_period = 0.1;
  const auto r = Simulate(arm, c, ConstantReference(Vec2::Zero()), NoDisturbance(2), {}, o, {});
  ASSERT_EQ(c.times.size(), 4u);
  EXPECT_DOUBLE_EQ(c.times[3], 0.3);
  EXPECT_EQ(r.samples, 4);
  EXPECT_EQ(r.status, SimStatus::kOk);
}

TEST(SimulationTest, HoldsGravityCompensatingTorqueAtRest) {
  // τ = G(q0) holds the arm still: every sample sees q = q0 (exactly, since q̈ = 0 at each stage).
  const model::TwoLinkArm arm;
  const Vec2 q0(0.5, -0.3);
  ConstantTorque c(arm.Gravity(q0));
  SimOptions o;
  o.t_final = 1.0;
  o.control_period = 0.01;
  double max_motion = 0;
  Simulate(arm, c, ConstantReference(q0), NoDisturbance(2), {q0, Vec2::Zero()}, o,
           {[&](const Sample& s) { max_motion = std::max(max_motion, (s.q - q0).norm()); }});
  EXPECT_LT(max_motion, 1e-12);
}

TEST(SimulationTest, DivergenceIsAResultWithItsTime) {
  const model::TwoLinkArm arm;
  ConstantTorque c(Vec2(5000, -5000));
  SimOptions o;
  o.t_final = 5;
  o.control_period = 1e-3;
  o.max_velocity = 100;
  const auto r = Simulate(arm, c, ConstantReference(Vec2::Zero()), NoDisturbance(2), {}, o, {});
  EXPECT_EQ(r.status, SimStatus::kDiverged);
  EXPECT_GT(r.t_end, 0.0);
  EXPECT_LT(r.t_end, 1.0);
  EXPECT_NE(r.message.find("max_velocity"), std::string::npos);
}

TEST(SimulationTest, RefusesARunThatWouldTakeTooManySteps) {
  const model::TwoLinkArm arm;
  control::ZeroTorque c(2);
  SimOptions o;
  o.t_final = 1e5;
  o.control_period = 1e-4;  // 1e9 samples
  EXPECT_THROW(Simulate(arm, c, ConstantReference(Vec2::Zero()), NoDisturbance(2), {}, o, {}),
               InputError);
  o.t_final = 1;
  o.control_period = 0;
  EXPECT_THROW(o.Validate(), InputError);
}

TEST(SimulationTest, RefusesAPeriodWhoseStepCountOverflows) {
  // 20 s / 1e-300 s = 2e301 samples: no integer holds that, so the count must be refused before
  // it is converted (it used to wrap and run zero steps, reporting ok).
  SimOptions o;
  o.control_period = 1e-300;
  o.max_steps = 1e300;  // even a user who lifts max_steps cannot ask for an uncountable run
  try {
    o.Validate();
    FAIL() << "accepted control_period = 1e-300";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("simulation.control_period"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("too many to count"), std::string::npos) << e.what();
  }
  // The same through the RK4 substep count: 1 s periods of 1e-300 s substeps.
  o.t_final = 1;
  o.control_period = 1;
  o.max_step = 1e-300;
  EXPECT_THROW(o.Validate(), InputError);
}

TEST(SimulationTest, MaxStepsCapsDormandPrince) {
  const model::TwoLinkArm arm;
  control::ZeroTorque c(2);
  SimOptions o;
  o.t_final = 2;
  o.control_period = 0.1;  // 20 control periods
  o.integrator = Integrator::kDormandPrince;
  o.rtol = o.atol = 1e-12;
  const InitialState x0{Vec2(1.0, 0.5), Vec2::Zero()};
  const auto free = Simulate(arm, c, ConstantReference(Vec2::Zero()), NoDisturbance(2), x0, o, {});
  ASSERT_EQ(free.status, SimStatus::kOk) << free.message;
  // A swinging arm at 1e-12 needs many steps per 0.1 s period.
  ASSERT_GT(free.integrator_steps, 100);
  o.max_steps = static_cast<double>(free.integrator_steps / 2);
  const auto capped = Simulate(arm, c, ConstantReference(Vec2::Zero()), NoDisturbance(2), x0, o, {});
  EXPECT_EQ(capped.status, SimStatus::kDiverged);
  EXPECT_LE(capped.integrator_steps, free.integrator_steps / 2);
  EXPECT_NE(capped.message.find("max_steps"), std::string::npos) << capped.message;
}

TEST(SimulationTest, Rk4AndDormandPrinceAgree) {
  const model::TwoLinkArm arm;
  control::ZeroTorque c(2);
  SimOptions o;
  o.t_final = 2;
  o.control_period = 1e-3;
  const InitialState x0{Vec2(0.3, 0.2), Vec2(0.1, -0.2)};
  const auto rk4 = Simulate(arm, c, ConstantReference(Vec2::Zero()), NoDisturbance(2), x0, o, {});
  o.integrator = Integrator::kDormandPrince;
  o.rtol = o.atol = 1e-11;
  const auto dp = Simulate(arm, c, ConstantReference(Vec2::Zero()), NoDisturbance(2), x0, o, {});
  // RK4 at h = 1 ms on a motion with |q̈| ~ 10: global error ~1e-9.
  EXPECT_LT((rk4.q_final - dp.q_final).norm(), 1e-7);
}

// The paper's arm seen through the general plant interface only: the simulator cannot recognize
// it, so it takes the general kernel (PlantData, virtual solve) instead of the 2-joint one.
class OpaqueTwoLink final : public model::ManipulatorPlant {
 public:
  explicit OpaqueTwoLink(const model::TwoLinkArm& arm) : arm_(arm) {
    set_friction(arm.friction());
    set_torque_limit(arm.torque_limit());
  }
  int num_joints() const override { return 2; }
  std::string description() const override { return "opaque two_link_arm"; }
  std::unique_ptr<ManipulatorPlant> Clone() const override { return std::make_unique<OpaqueTwoLink>(*this); }
  using ManipulatorPlant::Energy;
  double Energy(const JointVec& q, const JointVec& dq, model::PlantData* data) const override {
    return arm_.Energy(q, dq, data);
  }

 protected:
  void DoCompute(const JointVec& q, const JointVec& dq, model::PlantData* data) const override {
    arm_.Compute(q, dq, data);
  }
  void DoSolveMass(model::PlantData* data, JointVec* rhs) const override { arm_.SolveMass(data, rhs); }

 private:
  model::TwoLinkArm arm_;
};

// A PD law with a sine-varying feedforward, so that the torque changes at every sample.
class Pd final : public control::Controller {
 public:
  JointVec Compute(const control::ControlInput& in) override {
    return JointVec(30 * (in.q_ref - in.q) + 5 * (in.dq_ref - in.dq)).array() + 20 * std::sin(3 * in.t);
  }
  void Reset() override {}
  std::unique_ptr<Controller> Clone() const override { return std::make_unique<Pd>(*this); }
  std::string type() const override { return "pd"; }
};

TEST(SimulationTest, TheTwoJointKernelGivesTheGeneralKernelsBits) {
  // Friction (Coulomb too), a torque limit that clips, and a disturbance: every term of q̈.
  model::TwoLinkArm arm;
  model::FrictionParams friction;
  friction.viscous = Vec2(0.3, 0.1);
  friction.coulomb = Vec2(0.5, 0.2);
  arm.set_friction(friction);
  arm.set_torque_limit(JointVec::Constant(2, 25.0));
  const OpaqueTwoLink opaque(arm);
  const SineDisturbance disturbance(Vec2(2, 1), Vec2(5, 7), Vec2(0, 1));
  for (const Integrator integrator : {Integrator::kRk4, Integrator::kDormandPrince}) {
    SimOptions o;
    o.t_final = 2;
    o.control_period = 1e-3;
    o.integrator = integrator;
    std::vector<JointVec> fast, general;
    Pd pd;
    const InitialState x0{Vec2(0.4, -0.2), Vec2(0.1, 0.0)};
    const auto a = Simulate(arm, pd, SineReference(Vec2(1, 1), Vec2(1, 2), Vec2::Zero(), Vec2::Zero()), disturbance,
                            x0, o, {[&](const Sample& s) { fast.push_back(s.q); }});
    const auto b = Simulate(opaque, pd, SineReference(Vec2(1, 1), Vec2(1, 2), Vec2::Zero(), Vec2::Zero()),
                            disturbance, x0, o, {[&](const Sample& s) { general.push_back(s.q); }});
    ASSERT_EQ(a.status, SimStatus::kOk);
    ASSERT_EQ(fast.size(), general.size());
    for (size_t k = 0; k < fast.size(); ++k) {
      ASSERT_EQ(fast[k][0], general[k][0]) << "sample " << k;
      ASSERT_EQ(fast[k][1], general[k][1]) << "sample " << k;
    }
    EXPECT_EQ(a.integrator_steps, b.integrator_steps);
    EXPECT_EQ(a.dq_final, b.dq_final);
  }
}

// Drives the linear plant dy/dt = K y + u with a constant input of one entry per state.
class ConstantModelInput final : public control::Controller {
 public:
  ConstantModelInput(model::LinearPlant plant, JointVec u) : plant_(std::move(plant)), u_(std::move(u)) {}
  JointVec Compute(const control::ControlInput&) override { return u_; }
  void Reset() override {}
  std::unique_ptr<Controller> Clone() const override { return std::make_unique<ConstantModelInput>(*this); }
  std::string type() const override { return "constant_model_input"; }
  const model::LinearPlant* LinearModel() const override { return &plant_; }

 private:
  model::LinearPlant plant_;
  JointVec u_;
};

TEST(SimulationTest, ALinearModelPlantFollowsItsClosedForm) {
  // K = diag(-a): y_i(t) = e^{-a_i t} y_i(0) + (1 - e^{-a_i t}) u_i / a_i. The arm passed in is
  // not touched: the controller names the plant it drives.
  Eigen::Vector4d a(1.0, 2.0, 0.5, 3.0), u(0.3, -0.2, 1.0, 0.4), y0(0.5, -0.5, 0.1, 0.2);
  ConstantModelInput c(model::LinearPlant(MatrixX(a.asDiagonal()) * -1.0, "K"), JointVec(u));
  const model::TwoLinkArm arm;
  SimOptions o;
  o.t_final = 1;
  o.control_period = 1e-2;
  std::vector<double> t;
  std::vector<Eigen::Vector4d> y;
  std::vector<JointVec> tau;
  const auto r = Simulate(arm, c, ConstantReference(Vec2::Zero()), NoDisturbance(2), {y0.head<2>(), y0.tail<2>()},
                          o, {[&](const Sample& s) {
                            t.push_back(s.t);
                            y.push_back((Eigen::Vector4d() << s.q, s.dq).finished());
                            tau.push_back(s.tau);
                          }});
  ASSERT_EQ(r.status, SimStatus::kOk);
  ASSERT_EQ(y.size(), 101u);
  for (size_t k = 0; k < y.size(); ++k) {
    const Eigen::Vector4d e = (-a * t[k]).array().exp();
    const Eigen::Vector4d exact = e.cwiseProduct(y0) + (Eigen::Vector4d::Ones() - e).cwiseProduct(u).cwiseQuotient(a);
    EXPECT_LT((y[k] - exact).cwiseAbs().maxCoeff(), 1e-9) << "t = " << t[k];  // RK4 at h = 1e-2: ~h⁴
    ASSERT_EQ(tau[k].size(), 2);  // the first N of the 2N inputs are recorded
    EXPECT_EQ(tau[k], u.head<2>());
  }
}

TEST(SimulationTest, ALinearPlantRefusesAnOddOrTooLargeGenerator) {
  EXPECT_THROW(model::LinearPlant(MatrixX::Zero(3, 3), "K"), InputError);
  EXPECT_THROW(model::LinearPlant(MatrixX::Zero(2 * kMaxJoints, 2 * kMaxJoints), "K"), InputError);
  EXPECT_NO_THROW(model::LinearPlant(MatrixX::Zero(4, 4), "K"));
}

}  // namespace
}  // namespace koopctl::sim
