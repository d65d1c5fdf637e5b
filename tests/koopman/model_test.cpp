#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>

#include "test_data.hpp"

namespace koopctl::koopman {
namespace {

using testing::Config;
using testing::RandomMatrix;

// A pendulum-like 2-DoF data set with a state-dependent input gain, for nonlinear dictionaries.
Trajectories ArmLikeData(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Trajectories data;
  data.dt = 0.01;
  data.state_names = {"q1", "q2", "dq1", "dq2"};
  data.input_names = {"tau1", "tau2"};
  data.source = "arm.csv";
  for (int e = 0; e < 4; ++e) {
    MatrixX X(150, 4), U = RandomMatrix(150, 2, rng);
    X.row(0) = RandomMatrix(1, 4, rng);
    for (int k = 0; k + 1 < 150; ++k) {
      const auto x = X.row(k);
      const double gain = 1.0 / (2.0 + std::cos(x(1)));
      X(k + 1, 0) = x(0) + 0.01 * x(2);
      X(k + 1, 1) = x(1) + 0.01 * x(3);
      X(k + 1, 2) = x(2) + 0.01 * (-9.81 * std::sin(x(0)) + gain * U(k, 0));
      X(k + 1, 3) = x(3) + 0.01 * (-9.81 * std::sin(x(0) + x(1)) + gain * U(k, 1));
    }
    data.states.push_back(X);
    data.inputs.push_back(U);
  }
  return data;
}

// 4. Save and reload: the model predicts identically.
TEST(Model, JsonRoundTripPredictsIdentically) {
  const Trajectories data = ArmLikeData(1);
  const auto config = Config(
      {{"method", "edmdc"},
       {"seed", 17},
       {"dictionary",
        {{{"type", "identity"}},
         {{"type", "rbf"}, {"kernel", "gaussian"}, {"width", 1.5}, {"centers", {{"kmeans", 6}}}},
         {{"type", "hermite"}, {"degree", 2}},
         {{"type", "trig"}, {"of", {"q1", "q2"}}, {"sums", nlohmann::json::array({{"q1", "q2"}})}},
         {{"type", "input_product"}, {"dictionary", {{{"type", "trig"}, {"of", {"q2"}}}}}}}},
       {"regularization", {{"type", "ridge"}, {"lambda", 1e-8}}}});
  const KoopmanModel model = Identify(data, config).model;
  const std::string text = model.ToJson().dump();
  const KoopmanModel loaded = KoopmanModel::FromJson(nlohmann::json::parse(text), "model.json");
  // nlohmann writes the shortest representation that round-trips: the matrices are bit-equal.
  EXPECT_EQ(loaded.A(), model.A());
  EXPECT_EQ(loaded.B(), model.B());
  EXPECT_EQ(loaded.C(), model.C());
  EXPECT_EQ(loaded.ToJson().dump(), text);
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 20; ++trial) {
    const VectorX x = RandomMatrix(4, 1, rng), u = RandomMatrix(2, 1, rng);
    // 1e-12 is the contract; with bit-equal matrices and specs the predictions are equal.
    EXPECT_LT((loaded.PredictState(x, u) - model.PredictState(x, u)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(loaded.Lift(x), model.Lift(x));
  }
}

TEST(Model, AffineStepIsThePredictionSplitIntoDriftAndGain) {
  const KoopmanModel model =
      Identify(ArmLikeData(3),
               Config({{"method", "edmdc"},
                       {"dictionary",
                        {{{"type", "identity"}},
                         {{"type", "trig"}, {"of", {"q1"}}},
                         {{"type", "input_product"}, {"dictionary", {{{"type", "trig"}, {"of", {"q2"}}}}}}}}}))
          .model;
  std::mt19937_64 rng(4);
  const VectorX x = RandomMatrix(4, 1, rng), u = RandomMatrix(2, 1, rng);
  VectorX f0;
  MatrixX G;
  model.AffineStep(x, &f0, &G);
  // 1e-13: the same sums in a different order.
  EXPECT_LT((f0 + G * u - model.PredictState(x, u)).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_EQ(G.rows(), 4);
  EXPECT_EQ(G.cols(), 2);
}

TEST(Model, AugmentStatePutsTheNewestSampleFirst) {
  const KoopmanModel model(Method::kEdmdc, 0.1, {"y"}, {}, DictionaryList{{{IdentitySpec{}}, {DelaySpec{2}}}},
                           MatrixX::Identity(3, 3) * 0.5, MatrixX(3, 0), (MatrixX(1, 3) << 1, 0, 0).finished());
  const VectorX x = model.AugmentState((MatrixX(4, 1) << 9, 1, 2, 3).finished());
  EXPECT_EQ(x, (VectorX(3) << 3, 2, 1).finished());
  EXPECT_EQ(model.Lift(x), x);
}

// 7. The generator of an exactly (ZOH) discretized continuous system.
TEST(Model, GeneratorRecoversTheContinuousSystem) {
  const MatrixX F = (MatrixX(3, 3) << 0, 1, 0, -2, -0.5, 0.3, 0.1, 0, -1).finished();
  const MatrixX G = (MatrixX(3, 2) << 0, 0, 1, 0.5, 0, 1).finished();
  const double dt = 0.05;
  MatrixX M = MatrixX::Zero(5, 5);
  M.topLeftCorner(3, 3) = F * dt;
  M.topRightCorner(3, 2) = G * dt;
  const MatrixX E = M.exp();  // Van Loan: [[Ad, Bd], [0, I]]
  const MatrixX Ad = E.topLeftCorner(3, 3), Bd = E.topRightCorner(3, 2);
  const KoopmanModel direct(Method::kEdmdc, dt, {"a", "b", "c"}, {"u", "v"}, DictionaryList{{{IdentitySpec{}}}}, Ad,
                            Bd, MatrixX::Identity(3, 3));
  ASSERT_TRUE(direct.has_generator()) << direct.generator_reason();
  // 1e-10: expm and logm are each accurate to ~1e-14 for this well-conditioned 5 x 5; /dt gives 20x.
  EXPECT_LT((direct.F() - F).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((direct.G() - G).cwiseAbs().maxCoeff(), 1e-10);
  // Through identification on ZOH data: exact data, so the same up to the fit's rounding.
  Trajectories data = testing::LinearData(Ad, Bd, 3, 200, 9);
  data.dt = dt;
  const auto fitted = Identify(data, Config({{"method", "edmdc"}})).model;
  ASSERT_TRUE(fitted.has_generator());
  EXPECT_LT((fitted.F() - F).cwiseAbs().maxCoeff(), 1e-7);  // 1e-7: fit error ~1e-11 over dt = 0.05, cond ~100
  EXPECT_LT((fitted.G() - G).cwiseAbs().maxCoeff(), 1e-7);
  const auto j = fitted.ToJson();
  EXPECT_TRUE(j.at("generator").is_object());
}

TEST(Model, GeneratorIsRefusedForNegativeRealOrZeroEigenvalues) {
  for (const double bad : {-0.5, 0.0}) {
    SCOPED_TRACE(bad);
    const MatrixX A = (MatrixX(2, 2) << bad, 0.1, 0, 0.9).finished();
    const KoopmanModel model(Method::kEdmd, 0.1, {"a", "b"}, {}, DictionaryList{{{IdentitySpec{}}}}, A,
                             MatrixX(2, 0), MatrixX::Identity(2, 2));
    EXPECT_FALSE(model.has_generator());
    EXPECT_NE(model.generator_reason().find(bad < 0 ? "negative real axis" : "zero"), std::string::npos)
        << model.generator_reason();
    const auto j = model.ToJson();
    EXPECT_TRUE(j.at("generator").is_null());
    EXPECT_EQ(j.at("generator_reason"), model.generator_reason());
    EXPECT_FALSE(KoopmanModel::FromJson(j, "m.json").has_generator());
  }
}

TEST(Model, FromJsonRejectsWrongSizes) {
  const KoopmanModel model(Method::kEdmd, 0.1, {"a", "b"}, {}, DictionaryList{{{IdentitySpec{}}}},
                           MatrixX::Identity(2, 2), MatrixX(2, 0), MatrixX::Identity(2, 2));
  auto j = model.ToJson();
  j["A"] = {{1.0}};
  EXPECT_THROW(KoopmanModel::FromJson(j, "m.json"), InputError);
  j = model.ToJson();
  j["Aa"] = 1;
  EXPECT_THROW(KoopmanModel::FromJson(j, "m.json"), InputError);
}

// A model's fit.time is read when the model is loaded: validation data is read with the same checks.
KoopmanModel SmallModel() {
  return KoopmanModel(Method::kEdmd, 0.1, {"a", "b"}, {}, DictionaryList{{{IdentitySpec{}}}}, MatrixX::Identity(2, 2),
                      MatrixX(2, 0), MatrixX::Identity(2, 2));
}

TEST(Model, FitTimeIsReadWhenLoadedAndDefaultsWithout) {
  auto j = SmallModel().ToJson();
  j["fit"]["time"] = {{"tolerance", 0.01}, {"resample", "linear"}, {"mean_step", 0.1}, {"measured_later", 3}};
  const KoopmanModel loaded = KoopmanModel::FromJson(j, "m.json");
  EXPECT_EQ(loaded.time().resample, Resample::kLinear);
  EXPECT_EQ(loaded.time().tolerance, 0.01);
  const TimeOptions defaults;
  for (const nlohmann::json& fit : {nlohmann::json::object(), nlohmann::json{{"time", nlohmann::json::object()}}}) {
    j["fit"] = fit;
    const KoopmanModel plain = KoopmanModel::FromJson(j, "m.json");
    EXPECT_EQ(plain.time().resample, defaults.resample) << fit;
    EXPECT_EQ(plain.time().tolerance, defaults.tolerance) << fit;
  }
}

TEST(Model, BadFitTimeIsRefusedWithTheFileAndKeyPath) {
  auto j = SmallModel().ToJson();
  j["fit"]["time"] = {{"resample", "lin"}};
  try {
    KoopmanModel::FromJson(j, "m.json");
    FAIL() << "accepted resample \"lin\"";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("m.json: fit.time.resample"), std::string::npos) << what;
    EXPECT_NE(what.find("did you mean \"linear\""), std::string::npos) << what;
  }
  j["fit"]["time"] = {{"tolerance", 0.7}};  // above the declared 0.5
  EXPECT_THROW(KoopmanModel::FromJson(j, "m.json"), InputError);
  j["fit"]["time"] = {{"mean_step", "0.1"}};
  EXPECT_THROW(KoopmanModel::FromJson(j, "m.json"), InputError);
}

TEST(Model, TimeRecordRoundTripsAndLeavesOutWhatWasNotMeasured) {
  TimeRecord record;
  record.options.resample = Resample::kLinear;
  record.options.tolerance = 0.05;
  record.mean_step = 0.01, record.max_relative_deviation = 0.2;
  record.samples_read = 100, record.samples_resampled = 99;
  const nlohmann::json written = record.ToJson();
  const Json input = written;  // ConfigNode reads koopctl's (ordered) Json, and keeps a reference
  ConfigNode node(input, "t.json", "");
  const TimeRecord read = schema::Read<TimeRecord>(node);
  EXPECT_EQ(read.ToJson(), written);
  EXPECT_EQ(read.samples_resampled, 99);
  const nlohmann::json plain = TimeRecord{}.ToJson();
  EXPECT_EQ(plain, (nlohmann::json{{"tolerance", TimeOptions{}.tolerance}, {"resample", "none"}}));
}

}  // namespace
}  // namespace koopctl::koopman
