// The fits for control (issue 18): the multi-step objective's adjoint gradient, the stability
// constraint, bad input, and thread-count independence. Seeds are fixed in each test.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "../../src/koopman/fit_lbfgs.hpp"
#include "koopctl/koopman/dictionaries/basic.hpp"
#include "koopctl/koopman/dictionaries/concatenation.hpp"
#include "koopctl/koopman/dictionaries/input_product.hpp"
#include "koopctl/koopman/dictionaries/polynomial.hpp"
#include "koopctl/koopman/dictionaries/rbf.hpp"
#include "koopctl/koopman/dictionaries/trig.hpp"
#include "test_data.hpp"

namespace koopctl::koopman {
namespace {

using testing::Config;
using testing::LinearData;
using testing::RandomMatrix;
using testing::RandomStable;

// Identity lift of linear data: feature column k = [x_k; u_k], so Snapshots need no dictionary.
internal::Snapshots IdentitySnapshots(const Trajectories& data) {
  internal::Snapshots s;
  s.p = static_cast<int>(data.state_names.size());
  s.q = static_cast<int>(data.input_names.size());
  for (size_t e = 0; e < data.states.size(); ++e) {
    MatrixX f(s.p + s.q, data.states[e].rows());
    f << data.states[e].transpose(), data.inputs[e].transpose();
    s.pairs += f.cols() - 1;
    s.features.push_back(std::move(f));
  }
  return s;
}

// Central differences of f at x, step 1e-6 (1 + |x_i|): truncation O(step²) ~ 1e-12 and rounding
// ~ ε f / step ~ 1e-10 relative, both far below the 1e-6 asked of the analytic gradient.
double GradientError(const internal::Parametrization& f, std::vector<double> x) {
  std::vector<double> g(x.size());
  double cost = 0;
  EXPECT_TRUE(f.Evaluate(x.data(), &cost, g.data()));
  double err2 = 0, norm2 = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double h = 1e-6 * (1 + std::abs(x[i])), xi = x[i];
    double up = 0, down = 0;
    x[i] = xi + h;
    f.Evaluate(x.data(), &up, nullptr);
    x[i] = xi - h;
    f.Evaluate(x.data(), &down, nullptr);
    x[i] = xi;
    const double fd = (up - down) / (2 * h);
    err2 += (fd - g[i]) * (fd - g[i]), norm2 += g[i] * g[i];
  }
  return std::sqrt(err2 / norm2);
}

struct RolloutCase {
  Trajectories data;
  internal::Snapshots s;
  MatrixX A, B;
  VectorX d;
};

RolloutCase SmallRollout() {
  std::mt19937_64 rng(31);
  RolloutCase c;
  const MatrixX A = RandomStable(3, rng, 0.95), B = RandomMatrix(3, 2, rng);
  c.data = LinearData(A, B, 3, 25, 5, 0.05);
  c.s = IdentitySnapshots(c.data);
  // A point away from the truth, so every term of the gradient is nonzero.
  c.A = A + RandomMatrix(3, 3, rng, 0.05);
  c.B = B + RandomMatrix(3, 2, rng, 0.05);
  c.d = (RandomMatrix(5, 1, rng).array().abs() + 0.5).matrix();
  return c;
}

TEST(MultiStep, AdjointGradientMatchesCentralDifferences) {
  RolloutCase c = SmallRollout();
  std::mt19937_64 rng(32);
  const MatrixX weights = (RandomMatrix(6, 3, rng).array().abs() + 0.1).matrix();
  const internal::MultiStepObjective objective(c.s, c.data.states, 0, internal::MakeWindows(c.s, 6, 2),
                                               MatrixX::Identity(3, 3), weights, c.d, 1e-3);
  const internal::FreeParametrization free(&objective, c.d, 3, 2);
  EXPECT_LT(GradientError(free, free.FromModel(c.A, c.B)), 1e-6);
  // The stable map adds S, the Cayley-free contraction and S⁻¹: checked through the same rollout.
  const internal::StableParametrization stable(&objective, c.d, 3, 2, 1.0);
  const MatrixX A_inside = c.A * (0.9 / internal::SpectralRadius(c.A));
  EXPECT_LT(GradientError(stable, stable.FromModel(A_inside, c.B)), 1e-6);
}

TEST(MultiStep, StableParametrizationRoundTripsAndStaysInside) {
  std::mt19937_64 rng(33);
  const MatrixX A = RandomStable(4, rng, 0.97), B = RandomMatrix(4, 1, rng);
  const internal::OneStepObjective none(MatrixX::Identity(5, 5), MatrixX::Zero(5, 4), 0, 4);
  const internal::StableParametrization f(&none, VectorX::Ones(5), 4, 1, 1.0);
  std::vector<double> x = f.FromModel(A, B);
  MatrixX A2, B2;
  f.ToModel(x.data(), &A2, &B2);
  // 1e-9: the Lyapunov solve and the square roots of P (cond ~ 1/(1 - 0.97²) ~ 20) round.
  EXPECT_LT((A2 - A).norm(), 1e-9);
  // Any parameters give ρ(A) < 1: a large random M is squeezed below the bound.
  for (double& v : x) v += 10.0 * std::normal_distribution<double>(0, 1)(rng);
  f.ToModel(x.data(), &A2, &B2);
  EXPECT_LT(internal::SpectralRadius(A2), 1.0 + 1e-9);
}

nlohmann::json Linear(const nlohmann::json& extra) {
  nlohmann::json c = {{"method", "edmdc"}, {"dictionary", {{{"type", "identity"}}}},
                      {"regularization", {{"type", "ridge"}, {"lambda", 1e-8}}}};
  c.update(extra);
  return c;
}

TEST(Stability, InactiveWhenTheLeastSquaresFitIsStable) {
  std::mt19937_64 rng(40);
  const MatrixX A = RandomStable(3, rng, 0.8), B = RandomMatrix(3, 2, rng);
  const Trajectories data = LinearData(A, B, 4, 60, 41, 1e-3);
  const auto free = Identify(data, Config(Linear(nlohmann::json::object())));
  const auto constrained = Identify(data, Config(Linear({{"stability", {{"max_spectral_radius", 1}}}})));
  ASSERT_LT(internal::SpectralRadius(free.model.A()), 1.0);
  // 1e-8 (the bound): the unconstrained optimum is feasible, so it is the answer.
  EXPECT_LT((constrained.model.A() - free.model.A()).norm(), 1e-8);
  EXPECT_LT((constrained.model.B() - free.model.B()).norm(), 1e-8);
  EXPECT_FALSE(constrained.model.fit()["stability"]["active"].get<bool>());
}

// Short noisy data of x+ = A x + B u with ρ(A) = 0.99: the least-squares A comes out unstable.
TEST(Stability, HoldsAndBoundsTheRolloutWhereLeastSquaresIsUnstable) {
  std::mt19937_64 rng(50);
  const MatrixX A = RandomStable(4, rng, 0.99), B = RandomMatrix(4, 1, rng, 0.1);
  const Trajectories train = LinearData(A, B, 1, 14, 51, 0.2), test = LinearData(A, B, 5, 120, 52);
  const auto free = Identify(train, Config(Linear(nlohmann::json::object())));
  ASSERT_GT(internal::SpectralRadius(free.model.A()), 1.0) << "seed 51 no longer gives an unstable fit";
  for (const char* method : {"parametrized", "project"}) {
    for (const char* objective : {"one_step", "multi_step"}) {
      SCOPED_TRACE(std::string(method) + " " + objective);
      const auto c = Identify(train, Config(Linear({{"stability", {{"max_spectral_radius", 1}, {"method", method}}},
                                                    {"objective", objective}, {"horizon", 5}})));
      EXPECT_LE(internal::SpectralRadius(c.model.A()), 1.0 + 1e-9);
      EXPECT_LE(c.model.fit()["stability"]["spectral_radius"].get<double>(), 1.0 + 1e-9);
      // Bounded: from a unit start with zero input, 100 steps of a ρ <= 1 model stay within
      // the transient growth of a 4 x 4 matrix (10 is generous, the unstable fit exceeds it).
      const MatrixX roll = c.model.Rollout(VectorX::Ones(4), MatrixX::Zero(100, 1));
      EXPECT_TRUE(roll.allFinite());
      EXPECT_LT(roll.bottomRows(1).norm(), 10.0 * 2.0);
      const double nrmse_free = Validate(free.model, test, 50).nrmse.mean();
      const double nrmse = Validate(c.model, test, 50).nrmse.mean();
      EXPECT_LE(nrmse, nrmse_free) << "50-step nrmse " << nrmse << " against " << nrmse_free;
    }
  }
}

// Multi-step on data the lift cannot represent exactly (x+ = A x + B u + 0.3 sin(x) elementwise,
// identity lift): the one-step fit is biased for rollouts, and fitting the rollouts helps at 20.
TEST(MultiStep, ImprovesLongHorizonErrorOnHeldOutData) {
  std::mt19937_64 rng(60);
  const MatrixX A = RandomStable(3, rng, 0.95), B = RandomMatrix(3, 1, rng, 0.3);
  auto make = [&](int episodes, std::uint64_t seed) {
    Trajectories d = LinearData(A, B, episodes, 80, seed);
    for (size_t e = 0; e < d.states.size(); ++e)
      for (long k = 0; k + 1 < d.states[e].rows(); ++k)
        d.states[e].row(k + 1) = (A * d.states[e].row(k).transpose() + B * d.inputs[e].row(k).transpose() +
                                  0.3 * d.states[e].row(k).transpose().array().sin().matrix())
                                     .transpose();
    return d;
  };
  const Trajectories train = make(6, 61), test = make(6, 62);
  const auto one = Identify(train, Config(Linear(nlohmann::json::object())));
  const auto multi = Identify(train, Config(Linear({{"objective", "multi_step"}, {"horizon", 20}, {"stride", 2}})));
  const auto v1 = Validate(one.model, test, std::vector<int>{1, 20});
  const auto vm = Validate(multi.model, test, std::vector<int>{1, 20});
  EXPECT_LT(vm.per_horizon[1].nrmse.mean(), v1.per_horizon[1].nrmse.mean());
  const auto& ms = multi.model.fit()["multi_step"]["lbfgs"];
  EXPECT_LT(ms["final_objective"].get<double>(), ms["initial_objective"].get<double>());
}

TEST(MultiStep, SameBitsForAnyThreadCount) {
  std::mt19937_64 rng(70);
  const MatrixX A = RandomStable(3, rng), B = RandomMatrix(3, 2, rng);
  const Trajectories data = LinearData(A, B, 40, 60, 71, 0.05);  // several chunks of windows
  const auto config = Config(Linear({{"objective", "multi_step"}, {"horizon", 30}, {"lbfgs", {{"max_iterations", 10}}}}));
  MatrixX a1, a2;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    a1 = Identify(data, config).model.A();
  }
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    a2 = Identify(data, config).model.A();
  }
  EXPECT_EQ(a1, a2);
}

template <typename F>
void ExpectInputError(F f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no InputError, expected one naming " << part;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(ControlFit, BadInputNamesTheKey) {
  const Trajectories data = LinearData(MatrixX::Identity(2, 2) * 0.5, MatrixX::Ones(2, 1), 2, 30, 1);
  ExpectInputError([] { Config(Linear({{"objective", "multi_step"}, {"horizon", 0}})); }, "horizon");
  ExpectInputError([&] { Identify(data, Config(Linear({{"objective", "multi_step"}, {"horizon", 30}}))); }, "horizon");
  ExpectInputError([] { Config(Linear({{"stability", {{"max_spectral_radius", 0}}}})); }, "stability.max_spectral_radius");
  ExpectInputError([] { Config(Linear({{"stability", {{"max_spectral_radius", -1}}}})); }, "stability.max_spectral_radius");
  ExpectInputError([] { Config({{"method", "dmd"}, {"rank", 2}, {"objective", "multi_step"}}); }, "objective");
  ExpectInputError([] { Config(Linear({{"solver", "ceres"}, {"loss", {{"type", "huber"}, {"scale", 0}}}})); }, "loss.scale");
  ExpectInputError([] { Config(Linear({{"objective", "multi_step"}, {"solver", "ceres"}, {"loss", {{"type", "huber"}}}})); },
                   "loss.type");
}

TEST(MultiStep, StopsShortSaysSo) {
  std::mt19937_64 rng(80);
  const MatrixX A = RandomStable(3, rng), B = RandomMatrix(3, 2, rng);
  const Trajectories data = LinearData(A, B, 3, 40, 81, 0.05);
  const auto r = Identify(data, Config(Linear({{"objective", "multi_step"}, {"horizon", 10},
                                               {"lbfgs", {{"max_iterations", 1}}}})));
  EXPECT_EQ(r.status, IdentifyStatus::kNoConvergence);
  EXPECT_NE(r.Summary().find("NOT converged"), std::string::npos);
  EXPECT_FALSE(r.model.fit()["multi_step"]["lbfgs"]["converged"].get<bool>());
}

}  // namespace
}  // namespace koopctl::koopman

namespace koopctl::koopman {
namespace {

// IRLS (issue 18.3): 5 % of the snapshot targets of a linear system shifted by 20 (2e4 σ of the
// 1e-3 noise). One pair per episode, so a spike corrupts a target only, never a regressor.
TEST(Robust, IrlsRecoversTheCleanSystemWithEitherWeights) {
  std::mt19937_64 rng(99);
  const MatrixX A = RandomStable(3, rng), B = RandomMatrix(3, 2, rng);
  Trajectories data = LinearData(A, B, 1000, 2, 5, 1e-3);
  std::uniform_real_distribution<double> uniform(0, 1);
  for (auto& X : data.states)
    if (uniform(rng) < 0.05) X.row(1).array() += 20.0 * (uniform(rng) < 0.5 ? -1 : 1);
  const auto ridge = Identify(data, Config(Linear(nlohmann::json::object())));
  // > 1e-1: the outliers' mean shift drags the squared-loss A far from the truth.
  EXPECT_GT(testing::RelativeError(ridge.model.A(), A), 1e-1);
  for (const char* weights : {"snapshot", "entry"}) {
    SCOPED_TRACE(weights);
    const auto huber = Identify(data, Config(Linear({{"solver", "ceres"},
                                                     {"loss", {{"type", "huber"}, {"scale", 0.01}, {"weights", weights}}}})));
    // 1e-3 relative: 950 clean pairs at noise 1e-3 leave an error ~ 1e-3 / sqrt(950) per entry.
    EXPECT_LT(testing::RelativeError(huber.model.A(), A), 1e-3) << huber.message;
    EXPECT_EQ(huber.status, IdentifyStatus::kConverged) << huber.message;
    EXPECT_LT(huber.model.fit()["solver_summary"]["irls"]["iterations"].get<int>(), 50);
  }
  // The answer is the IRLS fixed point: with the weights of its own residuals, the weighted normal
  // equations, formed here from scratch, give it back. IRLS updates its sums by the pairs whose
  // weight moved; a wrong update would leave a point off by the outliers' pull (~1e-1).
  const auto huber = Identify(data, Config(Linear({{"solver", "ceres"}, {"loss", {{"type", "huber"}, {"scale", 0.01}}}})));
  const MatrixX Ah = huber.model.A(), Bh = huber.model.B();
  MatrixX gram = MatrixX::Zero(5, 5), cross = MatrixX::Zero(5, 3);
  long pairs = 0;
  for (size_t e = 0; e < data.states.size(); ++e) {
    VectorX theta(5);
    theta << data.states[e].row(0).transpose(), data.inputs[e].row(0).transpose();
    const VectorX next = data.states[e].row(1).transpose();
    const double s2 = (next - Ah * theta.head(3) - Bh * theta.tail(2)).squaredNorm();
    const double w = s2 <= 0.01 * 0.01 ? 1.0 : 0.01 / std::sqrt(s2);
    gram += w * theta * theta.transpose();
    cross += w * theta * next.transpose();
    ++pairs;
  }
  gram.diagonal().array() += 1e-8 * static_cast<double>(pairs);
  const MatrixX W = gram.ldlt().solve(cross);
  // 1e-6: IRLS stops at a 1e-10 relative change of the objective, not at the exact fixed point.
  EXPECT_LT(testing::RelativeError(MatrixX(W.topRows(3).transpose()), Ah), 1e-6);
  EXPECT_LT(testing::RelativeError(MatrixX(W.bottomRows(2).transpose()), Bh), 1e-6);
}

}  // namespace
}  // namespace koopctl::koopman

// The multi-step fit with input_product terms (issue 18, must-show 1, second part): φ is rolled
// forward from the predicted state as validate does, and the adjoint carries ∂φ/∂x.
namespace koopctl::koopman {
namespace {

using testing::Config;
using testing::LinearData;
using testing::RandomMatrix;
using testing::RandomStable;

// Central differences of a dictionary at x (step 1e-6): O(1e-12) truncation, O(1e-10) rounding.
double JacobianError(const Dictionary& dict, const VectorX& x, const VectorX& u) {
  const int n = dict.state_dim(), r = dict.size();
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jac(r, n);
  EXPECT_TRUE(dict.DoJacobian(x.data(), u.data(), jac.data())) << dict.type();
  MatrixX fd(r, n);
  VectorX up(r), down(r), xp = x;
  for (int a = 0; a < n; ++a) {
    const double h = 1e-6 * (1 + std::abs(x[a]));
    xp[a] = x[a] + h;
    dict.DoLift(xp.data(), u.data(), up.data());
    xp[a] = x[a] - h;
    dict.DoLift(xp.data(), u.data(), down.data());
    xp[a] = x[a];
    fd.col(a) = (up - down) / (2 * h);
  }
  return (MatrixX(jac) - fd).norm() / fd.norm();
}

TEST(DictionaryJacobian, MatchesCentralDifferencesForEveryStateType) {
  std::mt19937_64 rng(90);
  const std::vector<std::string> names = testing::Names("x", 3);
  const VectorX x = RandomMatrix(3, 1, rng), u = RandomMatrix(2, 1, rng);
  std::vector<std::shared_ptr<const Dictionary>> items = {
      std::make_shared<IdentityDictionary>(names),
      std::make_shared<MonomialDictionary>(names, 3),
      std::make_shared<HermiteDictionary>(names, 3, VectorX::Constant(3, 0.2), VectorX::Constant(3, 0.7)),
      std::make_shared<TrigDictionary>(names, std::vector<int>{0, 2}, std::vector<std::pair<int, int>>{{0, 2}, {1, 1}}),
      std::make_shared<RbfDictionary>(names, RbfKernel::kThinPlate, 0.8, RandomMatrix(4, 3, rng)),
      std::make_shared<RbfDictionary>(names, RbfKernel::kGaussian, 1.3, RandomMatrix(4, 3, rng)),
      std::make_shared<RbfDictionary>(names, RbfKernel::kMultiquadric, 0.5, RandomMatrix(4, 3, rng))};
  for (const auto& item : items) EXPECT_LT(JacobianError(*item, x, u), 1e-7) << item->type();
  // The constant's Jacobian is exactly zero (no differences to compare with).
  const ConstantDictionary constant(3);
  double c[3] = {1, 1, 1};
  EXPECT_TRUE(constant.DoJacobian(x.data(), nullptr, c));
  EXPECT_EQ(Eigen::Map<VectorX>(c, 3).norm(), 0.0);
  // input_product over a concatenation: u_i ∂ψ_j/∂x.
  items.push_back(std::make_shared<ConstantDictionary>(3));
  const InputProductDictionary product(std::make_unique<ConcatenatedDictionary>(3, items), testing::Names("u", 2));
  EXPECT_LT(JacobianError(product, x, u), 1e-7);
}

// x = identity lift of 3 states, 2 inputs; φ = [u, ψ_u(x) ⊗ u] with ψ_u = trig + Hermite 2.
struct FedBackCase {
  Trajectories data;
  internal::Snapshots s;
  std::shared_ptr<const ConcatenatedDictionary> input_lift;
  MatrixX A, B;
  VectorX d;
};

FedBackCase FedBack() {
  std::mt19937_64 rng(91);
  FedBackCase c;
  const MatrixX A = RandomStable(3, rng, 0.9), B = RandomMatrix(3, 2, rng, 0.5);
  c.data = LinearData(A, B, 3, 25, 92, 0.05);
  const std::vector<std::string> names = testing::Names("x", 3);
  std::vector<std::shared_ptr<const Dictionary>> inner = {
      std::make_shared<TrigDictionary>(names, std::vector<int>{1}, std::vector<std::pair<int, int>>{}),
      std::make_shared<HermiteDictionary>(names, 2, VectorX::Zero(3), VectorX::Ones(3))};
  c.input_lift = std::make_shared<ConcatenatedDictionary>(
      3, std::vector<std::shared_ptr<const Dictionary>>{std::make_shared<InputProductDictionary>(
             std::make_unique<ConcatenatedDictionary>(3, inner), testing::Names("u", 2))});
  const int r = c.input_lift->size();
  c.s.p = 3;
  c.s.q = 2 + r;
  for (size_t e = 0; e < c.data.states.size(); ++e) {
    const MatrixX& X = c.data.states[e];
    const MatrixX& U = c.data.inputs[e];
    MatrixX f(c.s.p + c.s.q, X.rows());
    for (long k = 0; k < X.rows(); ++k) {
      f.col(k).head(3) = X.row(k).transpose();
      f.col(k).segment(3, 2) = U.row(k).transpose();
      const VectorX xk = X.row(k).transpose(), uk = U.row(k).transpose();
      c.input_lift->DoLift(xk.data(), uk.data(), &f(5, k));
    }
    c.s.pairs += f.cols() - 1;
    c.s.features.push_back(std::move(f));
  }
  c.A = A + RandomMatrix(3, 3, rng, 0.05);
  c.B = MatrixX::Zero(3, c.s.q);
  c.B.leftCols(2) = B;
  c.B.rightCols(r) = RandomMatrix(3, r, rng, 0.05);
  c.d = (RandomMatrix(c.s.q + 3, 1, rng).array().abs() + 0.5).matrix();
  return c;
}

TEST(MultiStep, FedBackGradientMatchesCentralDifferences) {
  const FedBackCase c = FedBack();
  std::mt19937_64 rng(93);
  const MatrixX weights = (RandomMatrix(6, 3, rng).array().abs() + 0.1).matrix();
  const internal::MultiStepObjective objective(c.s, c.data.states, 0, internal::MakeWindows(c.s, 6, 2),
                                               MatrixX::Identity(3, 3), weights, c.d, 1e-3, c.input_lift.get());
  const internal::FreeParametrization free(&objective, c.d, 3, c.s.q);
  EXPECT_LT(GradientError(free, free.FromModel(c.A, c.B)), 1e-6);
  // The feedback matters: with φ as recorded the objective differs.
  const internal::MultiStepObjective recorded(c.s, c.data.states, 0, internal::MakeWindows(c.s, 6, 2),
                                              MatrixX::Identity(3, 3), weights, c.d, 1e-3);
  double j_fed = 0, j_recorded = 0;
  ASSERT_TRUE(objective.Evaluate(c.A, c.B, &j_fed, nullptr, nullptr));
  ASSERT_TRUE(recorded.Evaluate(c.A, c.B, &j_recorded, nullptr, nullptr));
  EXPECT_GT(std::abs(j_fed - j_recorded), 1e-6 * j_recorded);
}

// The fit's per-horizon error is validate's: the same model scored both ways at H.
TEST(MultiStep, FedBackRolloutIsTheOneValidateScores) {
  const FedBackCase c = FedBack();
  const int H = 7;
  DictionaryList list;
  list.specs.push_back(IdentityDictionary(c.data.state_names).Spec());
  for (const auto& item : c.input_lift->items()) list.specs.push_back(item->Spec());
  const KoopmanModel model(Method::kEdmdc, c.data.dt, c.data.state_names, c.data.input_names, list, c.A, c.B,
                           MatrixX::Identity(3, 3));
  const internal::MultiStepObjective objective(c.s, c.data.states, 0, internal::MakeWindows(c.s, H, 1),
                                               model.C(), MatrixX::Ones(H, 3), VectorX::Ones(c.s.q + 3), 0,
                                               c.input_lift.get());
  const VectorX mse = objective.HorizonMse(model.A(), model.B()).row(H - 1).transpose();
  const ValidationResult v = Validate(model, c.data, H);
  ASSERT_EQ(v.windows, objective.windows());
  EXPECT_LT((v.rmse.cwiseAbs2() - mse).norm(), 1e-12 * mse.norm());
}

}  // namespace
}  // namespace koopctl::koopman
