// Controller::SetGain: a controller retuned in place must behave exactly as one built from its
// file with the new value (the tuner relies on it), and bad names or values must be refused
// without changing the controller.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "koopctl/control/factory.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/model/two_link_arm.hpp"

namespace koopctl::control {
namespace {

ControllerContext GainsContext() {
  ControllerContext c;
  c.plant = std::make_shared<model::TwoLinkArm>();
  c.control_period = 1e-3;
  c.t_final = 0.5;
  return c;
}

std::unique_ptr<Controller> MakeFromJson(const Json& spec) {
  ConfigNode node(spec, "p.json", "controllers.c");
  return MakeController(node, GainsContext());
}

// A discrete double integrator as a Koopman model file (identity lift), for KFOSMC.
std::string DoubleIntegratorModel() {
  const double dt = 0.01;
  MatrixX A = MatrixX::Identity(4, 4), B = MatrixX::Zero(4, 2);
  A(0, 2) = A(1, 3) = dt;
  B(2, 0) = B(3, 1) = dt;
  const koopman::KoopmanModel model(koopman::Method::kEdmdc, dt, {"q1", "q2", "dq1", "dq2"}, {"tau1", "tau2"},
                                    koopman::DictionaryList{{{koopman::IdentitySpec{}}}}, A, B, MatrixX::Identity(4, 4));
  const std::string path = ::testing::TempDir() + "/koopctl_gains_model_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".json";
  std::ofstream(path) << model.ToJson().dump();
  return path;
}

// 500 samples of a closed loop-like input sequence (no plant: the controller's output alone).
std::vector<Vec2> Torques(Controller& c) {
  c.Reset();
  std::vector<Vec2> out;
  for (int k = 0; k < 500; ++k) {
    const double t = 1e-3 * k;
    const Vec2 q(0.3 * std::sin(3 * t) + 1.0, 0.2 * std::cos(2 * t));
    const Vec2 dq(0.9 * std::cos(3 * t), -0.4 * std::sin(2 * t));
    out.push_back(c.Compute({t, q, dq, Vec2(std::sin(t), std::sin(t)), Vec2(std::cos(t), std::cos(t)),
                             Vec2(-std::sin(t), -std::sin(t))}));
  }
  return out;
}

struct Case {
  Json base;          // built, then retuned
  std::string gain;
  int joint;
  double value;
  Json direct;        // built with the value from the start
};

TEST(Gains, SetGainEqualsBuildingWithTheValue) {
  const std::string model = DoubleIntegratorModel();
  const Json fosmc = {{"type", "fosmc"}, {"fractional", {{"method", "fast"}}}};
  const auto with = [](Json j, const std::string& key, const Json& value) {
    j[key] = value;
    return j;
  };
  const Json kfosmc = {{"type", "kfosmc"}, {"model", model}};
  const std::vector<Case> cases = {
      {{{"type", "pid"}}, "kp", -1, 77.5, {{"type", "pid"}, {"kp", 77.5}}},
      {{{"type", "pid"}}, "kd", 1, 3.5, {{"type", "pid"}, {"kd", {20, 3.5}}}},
      {{{"type", "pid"}}, "ki", 0, 0.25, {{"type", "pid"}, {"ki", {0.25, 10}}}},
      {fosmc, "alpha", -1, 4.0, with(fosmc, "alpha", 4.0)},
      {fosmc, "beta", 1, 9.0, with(fosmc, "beta", Json::array({5, 9.0}))},
      {fosmc, "kr", -1, 22.0, with(fosmc, "kr", 22.0)},
      // A new order rebuilds the fractional operators.
      {fosmc, "mu", -1, 0.4, with(fosmc, "mu", 0.4)},
      {kfosmc, "mu", -1, 0.6, with(kfosmc, "mu", 0.6)},
      {kfosmc, "alpha", 0, 2.0, with(kfosmc, "alpha", Json::array({2.0, 10}))},
      {kfosmc, "regularization", -1, 1e-3, with(kfosmc, "regularization", 1e-3)},
  };
  for (const Case& c : cases) {
    auto retuned = MakeFromJson(c.base);
    auto direct = MakeFromJson(c.direct);
    const std::vector<Vec2> before = Torques(*retuned);
    retuned->SetGain(c.gain, c.joint, c.value, "p.json: controllers.c");
    const std::vector<Vec2> after = Torques(*retuned), expected = Torques(*direct);
    // The same arithmetic on the same parameters: equal to the last bit.
    EXPECT_EQ(after, expected) << c.base.dump() << " " << c.gain;
    EXPECT_NE(after, before) << c.gain << ": the gain had no effect, so the test proves nothing";
    // A clone keeps the new value.
    EXPECT_EQ(Torques(*retuned->Clone()), expected) << c.gain;
  }
}

TEST(Gains, BadNamesAndValuesAreRefusedAndChangeNothing) {
  auto pid = MakeFromJson({{"type", "pid"}});
  EXPECT_EQ(pid->GainNames(), (std::vector<std::string>{"kp", "ki", "kd"}));
  const std::vector<Vec2> before = Torques(*pid);
  const auto message = [&](Controller& c, const std::string& name, int joint, double value) {
    try {
      c.SetGain(name, joint, value, "p.json: controllers.c");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(*pid, "kpp", -1, 1).find("controllers.c.kpp: not a gain of a pid controller (gains: kp, ki, kd); "
                                             "did you mean \"kp\"?"),
            std::string::npos);
  EXPECT_NE(message(*pid, "kp", 0, -1).find("controllers.c.kp[0]: expected a finite value >= 0, got -1"), std::string::npos);
  EXPECT_EQ(Torques(*pid), before);  // the refused value did not stick

  auto fosmc = MakeFromJson({{"type", "fosmc"}});
  EXPECT_NE(message(*fosmc, "mu", -1, 1.5).find("controllers.c.mu: expected a value in (0, 1), got 1.5"), std::string::npos);
  EXPECT_NE(message(*fosmc, "mu", 1, 0.5).find("one order for every joint"), std::string::npos);
  EXPECT_NE(message(*fosmc, "kr", -1, 0).find("controllers.c.kr[0]: expected a finite value > 0"), std::string::npos);
  auto none = MakeFromJson({{"type", "none"}});
  EXPECT_NE(message(*none, "kp", -1, 1).find("gains: none"), std::string::npos);
}

}  // namespace
}  // namespace koopctl::control
