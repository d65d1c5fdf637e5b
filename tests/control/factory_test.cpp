#include "koopctl/control/factory.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <fstream>

#include "koopctl/core/error.hpp"
#include "koopctl/model/two_link_arm.hpp"

namespace koopctl::control {
namespace {

ControllerContext Context() {
  ControllerContext c;
  c.plant = std::make_shared<model::TwoLinkArm>();
  c.control_period = 1e-3;
  c.t_final = 1;
  return c;
}

std::unique_ptr<Controller> Make(const std::string& text) {
  const Json j = Json::parse(text);
  ConfigNode node(j, "p.json", "controllers.c");
  return MakeController(node, Context());
}

// A discrete double integrator q⁺ = q + Δ q̇, q̇⁺ = q̇ + Δ τ as a Koopman model file (identity lift).
std::string WriteDoubleIntegratorModel() {
  const double dt = 0.01;
  MatrixX A = MatrixX::Identity(4, 4), B = MatrixX::Zero(4, 2);
  A(0, 2) = A(1, 3) = dt;
  B(2, 0) = B(3, 1) = dt;
  const koopman::KoopmanModel model(koopman::Method::kEdmdc, dt, {"q1", "q2", "dq1", "dq2"}, {"tau1", "tau2"},
                                    koopman::DictionaryList{{{koopman::IdentitySpec{}}}}, A, B,
                                    MatrixX::Identity(4, 4));
  // One file per test: ctest runs the test cases in parallel processes.
  const std::string path = ::testing::TempDir() + "/koopctl_double_integrator_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".json";
  std::ofstream(path) << model.ToJson().dump();
  return path;
}

// The minimal block of each type.
std::string MinimalSpec(const std::string& type) {
  if (type == "kfosmc") return R"({"type": "kfosmc", "model": ")" + WriteDoubleIntegratorModel() + R"("})";
  if (type == "koopman_mpc") return R"({"type": "koopman_mpc", "model": ")" + WriteDoubleIntegratorModel() + R"("})";
  return R"({"type": ")" + type + R"("})";
}

// The contract every registered controller meets: finite torque of the right size, Reset()
// repeats a run exactly, Clone() behaves the same.
TEST(ControllerFactoryTest, EveryTypeMeetsTheContract) {
  for (const auto& type : ControllerTypes()) {
    SCOPED_TRACE(type);
    auto c = Make(MinimalSpec(type));
    EXPECT_EQ(c->type(), type);
    std::vector<Vec2> first;
    ControlInput in{0.0, Vec2(0.3, 0.1), Vec2(0.0, 0.2), Vec2(0.5, 0.5), Vec2(1, 1), Vec2(0, 0)};
    for (int k = 0; k < 20; ++k) {
      in.t = k * 1e-3;
      in.q[1] += 1e-3;
      first.push_back(c->Compute(in));
      EXPECT_TRUE(first.back().allFinite());
      std::vector<double> signals(c->SignalNames().size());
      c->Signals(signals);
    }
    auto clone = c->Clone();
    EXPECT_EQ(clone->Compute(in), c->Compute(in));
    c->Reset();
    in.q = Vec2(0.3, 0.1);
    for (int k = 0; k < 20; ++k) {
      in.t = k * 1e-3;
      in.q[1] += 1e-3;
      EXPECT_EQ(c->Compute(in), first[k]);
    }
  }
}

TEST(ControllerFactoryTest, ErrorsNameTheKey) {
  const auto message = [](const std::string& text) {
    try {
      Make(text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(R"({"type": "pid", "kpp": 3})"),
            "koopctl: p.json: controllers.c.kpp: unknown key (did you mean \"kp\"?)");
  EXPECT_EQ(message(R"({"type": "fosmc", "mu": 1.5})"),
            "koopctl: p.json: controllers.c.mu: expected a finite number > 0 and < 1, got 1.5");
  EXPECT_EQ(message(R"({"type": "pdi"})"),
            "koopctl: p.json: controllers.c.type: expected one of \"pid\", \"fosmc\", \"kfosmc\", \"koopman_mpc\", \"none\", "
            "got "
            "\"pdi\" (did you mean \"pid\"?)");
  EXPECT_NE(message(R"({"type": "fosmc", "fractional": {"method": "fastest"}})").find("fractional.method"),
            std::string::npos);
  EXPECT_EQ(message(R"({"type": "pid", "kp": [1, 2, 3]})"),
            "koopctl: p.json: controllers.c.kp: expected 2 values (one per joint of two_link_arm), got 3");
  // The reader's range for fractional.tolerance is the operator's, [1e-14, 1e-2] (it was (0, 1)
  // here, so 0.5 passed the reader and failed in the operator with no file or key).
  EXPECT_EQ(message(R"({"type": "fosmc", "fractional": {"method": "fast", "tolerance": 0.5}})"),
            "koopctl: p.json: controllers.c.fractional.tolerance: expected a finite number >= 1e-14 and <= "
            "0.01, got 0.5");
  EXPECT_EQ(message(R"({"type": "fosmc", "fractional": {"form": {"derivative": "caputo", "integrl": "rl"}}})"),
            "koopctl: p.json: controllers.c.fractional.form.integrl: unknown key (did you mean \"integral\"?)");
}

// An inline recipe is read as declared when the block is read, before (and without) running it.
TEST(ControllerFactoryTest, InlineRecipesAreReadAsDeclared) {
  const auto read = [](const std::string& identify, const std::string& extra = "", long episodes = 1) {
    const Json j = Json::parse(R"({"type": "kfosmc", "model": {"collect": {"episodes": )" + std::to_string(episodes) +
                               R"(, "samples": 10, "sample_time": 0.01, "seed": 0, "excitation": {"type": "multisine",
                               "amplitude": 1}}, "identify": )" + identify + extra + "}}");
    ConfigNode node(j, "p.json", "controllers.c");
    try {
      const auto spec = ReadController(node);
      EXPECT_EQ(schema::WriteValue(spec)["model"], j["model"]);  // kept as written
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(read(R"({"method": "edmdc"})"), "no error");
  const std::string typo = read(R"({"regularisation": {"lambda": 1e-6}})");
  EXPECT_NE(typo.find("p.json: controllers.c.model.identify"), std::string::npos) << typo;
  EXPECT_NE(typo.find("did you mean \"regularization\""), std::string::npos) << typo;
  EXPECT_NE(read("{}", R"(, "colect": {})").find("controllers.c.model.colect"), std::string::npos);
  EXPECT_NE(read("{}", "", 0).find("controllers.c.model.collect.episodes"), std::string::npos);
  EXPECT_NE(read("[]").find("controllers.c.model.identify"), std::string::npos);
}

TEST(ControllerFactoryTest, FractionalValidationNamesItsLocation) {
  // The path that does not go through the reader (tuning sets gains on built parameters).
  FosmcParams p;
  p.fractional.tolerance = 0.5;
  try {
    p.Validate("p.json: controllers.fosmc");
    FAIL() << "accepted tolerance 0.5";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "koopctl: p.json: controllers.fosmc.fractional.tolerance: expected a finite number >= 1e-14 and "
              "<= 0.01, got 0.5");
  }
}

TEST(ControllerFactoryTest, ModelSpaceEntriesMustBeNumbers) {
  const std::string path = ::testing::TempDir() + "/koopctl_model_space_string_entry.json";
  std::ofstream(path) << R"({"A": [[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, "x"], [0, 0, 0, 0]]})";
  try {
    Make(R"({"type": "kfosmc", "mode": "model_space", "model": ")" + path + R"("})");
    FAIL() << "accepted a string entry";
  } catch (const InputError& e) {  // not nlohmann's type_error (exit 1, no file or key)
    EXPECT_EQ(std::string(e.what()), "koopctl: " + path + ": A[2][3]: expected a finite number, got \"x\"");
  }
}

TEST(ControllerFactoryTest, KfosmcInvertsTheModelsInputGain) {
  // On the double integrator the model's acceleration is exactly τ, so KFOSMC's torque is the
  // FOSMC law's desired acceleration. At the first sample, with e = 0 (Caputo terms and the RL
  // integral zero), s = ė and the corrected law's D_RL^μ ė is one GL term T^-μ ė:
  // v = q̈_d + α T^-μ ė + K_r s, with α = K_r = 10, μ = 0.75 (the defaults) and T = 1 ms.
  auto c = Make(MinimalSpec("kfosmc"));
  const ControlInput in{0.0, Vec2(0.3, 0.1), Vec2(0.0, 0.2), Vec2(0.3, 0.1), Vec2(1, 1), Vec2(0.5, -0.5)};
  const Vec2 de = in.dq_ref - in.dq;
  const Vec2 expected = in.ddq_ref + 10 * std::pow(1e-3, -0.75) * de + 10 * de;
  // λ = 1e-9 relative regularization shrinks τ by about 1e-9 relative (|v| ≈ 2e3 here): agreement
  // to 1e-8 of |v|.
  EXPECT_NEAR((c->Compute(in) - expected).norm(), 0, 1e-8 * expected.norm());
}

TEST(ControllerFactoryTest, KfosmcLeavesThePlantsLimitToThePlant) {
  // Without its own limit KFOSMC returns what it asks for; the plant clips it (its Saturate is
  // the same clamp), so the command stays visible.
  ControllerContext context = Context();
  auto arm = std::make_shared<model::TwoLinkArm>();
  arm->set_torque_limit(Vec2(0.5, 0.25));
  context.plant = arm;
  // The shortcut law: its first sample has no initial-value kick, so the command is the small
  // (10.5, 7.5) worked out for the test below; the limit, not the law, is under test here.
  const Json j = Json::parse(R"({"type": "kfosmc", "variant": "shortcut", "model": ")" + WriteDoubleIntegratorModel() +
                             R"("})");
  ConfigNode node(j, "p.json", "controllers.c");
  auto c = MakeController(node, context);
  const ControlInput in{0.0, Vec2(0.3, 0.1), Vec2(0.0, 0.2), Vec2(0.3, 0.1), Vec2(1, 1), Vec2(0.5, -0.5)};
  const Vec2 tau = c->Compute(in);
  EXPECT_NEAR((tau - Vec2(10.5, 7.5)).norm(), 0, 1e-7);
  EXPECT_EQ(arm->Saturate(tau), Vec2(0.5, 0.25));
}

TEST(ControllerFactoryTest, KfosmcClampsToItsTorqueLimit) {
  const std::string spec = R"({"type": "kfosmc", "torque_limit": [0.5, 0.25], "model": ")" +
                           WriteDoubleIntegratorModel() + R"("})";
  auto c = Make(spec);
  const ControlInput in{0.0, Vec2(0.3, 0.1), Vec2(0.0, 0.2), Vec2(0.3, 0.1), Vec2(1, 1), Vec2(0.5, -0.5)};
  EXPECT_EQ(c->Compute(in), Vec2(0.5, 0.25));  // unclamped: (10.5, 7.5) with the shortcut law, more with the kick
}

TEST(ControllerFactoryTest, NominalModelCanDifferFromThePlant) {
  // A PID with acceleration output maps through its own model: a heavier nominal m2 gives a
  // different torque for the same input.
  auto a = Make(R"({"type": "pid", "output": "acceleration"})");
  auto b = Make(R"({"type": "pid", "output": "acceleration", "model": {"m2": 1.5}})");
  const ControlInput in{0.0, Vec2(0.3, 0.1), Vec2(0.0, 0.2), Vec2(0.5, 0.5), Vec2(1, 1), Vec2(0, 0)};
  EXPECT_GT((a->Compute(in) - b->Compute(in)).norm(), 1e-3);
}

}  // namespace
}  // namespace koopctl::control
