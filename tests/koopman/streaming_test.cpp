// Streaming identification (issue 19): Θ formed chunk by chunk equals an in-memory fit, the model
// is the same bytes for any thread count, the residuals from the normal equations equal the
// explicit sum, `auto` keeps LDLT where it used to take the COD, and
// solves that hold all of Θ state their memory.

#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <Eigen/Cholesky>

#include "test_data.hpp"

namespace koopctl::koopman {
namespace {

using testing::Config;
using testing::LinearData;
using testing::RandomMatrix;
using testing::RandomStable;
using testing::RelativeError;

MatrixX StackedAB(const KoopmanModel& m) {
  MatrixX ab(m.A().rows(), m.A().cols() + m.B().cols());
  ab << m.A(), m.B();
  return ab;
}

// Episodes longer than a chunk (1024 pairs), one shorter than the lag + 2 (a single usable sample,
// no pair) and one of two pairs, so chunks end inside and at the end of episodes.
Trajectories ChunkedData() {
  std::mt19937_64 rng(5);
  const MatrixX A = RandomStable(3, rng, 0.95), B = RandomMatrix(3, 2, rng);
  Trajectories data = LinearData(A, B, 3, 2600, 19, 1e-3);
  const Trajectories extra = LinearData(A, B, 2, 4, 20, 1e-3);
  data.states.push_back(extra.states[0].topRows(2)), data.inputs.push_back(extra.inputs[0].topRows(2));
  data.states.push_back(extra.states[1].topRows(4)), data.inputs.push_back(extra.inputs[1].topRows(4));
  return data;
}

const nlohmann::json kLift = {{"method", "edmdc"},
                              {"dictionary",
                               {{{"type", "identity"}},
                                {{"type", "trig"}, {"of", {"x1"}}},
                                {{"type", "delay"}, {"lags", 1}},
                                {{"type", "input_product"}, {"dictionary", {{{"type", "trig"}, {"of", {"x2"}}}}}}}},
                              {"regularization", {{"type", "ridge"}, {"lambda", 1e-2}}}};

// The in-memory fit computed independently: every pair (x̃_k, x̃_{k+1}) of one episode lifted
// by the model's own dictionary, Θ and Y stacked whole, (ΘᵀΘ/N + λI) W = ΘᵀY/N by a plain
// product and Eigen's LLT.
MatrixX InMemoryFit(const KoopmanModel& model, const Trajectories& data, double lambda) {
  const int p = model.lifted_dim(), q = model.feature_dim(), d = model.delay();
  std::vector<VectorX> theta, target;
  for (size_t e = 0; e < data.states.size(); ++e) {
    const MatrixX& X = data.states[e];
    for (long k = d; k + 1 < X.rows(); ++k) {
      VectorX row(p + q);
      row << model.Lift(model.AugmentState(X.topRows(k + 1))),
          model.InputFeatures(model.AugmentState(X.topRows(k + 1)), data.inputs[e].row(k).transpose());
      theta.push_back(row);
      target.push_back(model.Lift(model.AugmentState(X.topRows(k + 2))));
    }
  }
  const long n = static_cast<long>(theta.size());
  MatrixX T(n, p + q), Y(n, p);
  for (long i = 0; i < n; ++i) T.row(i) = theta[i].transpose(), Y.row(i) = target[i].transpose();
  MatrixX g = T.transpose() * T / static_cast<double>(n);
  g.diagonal().array() += lambda;
  return g.llt().solve(T.transpose() * Y / static_cast<double>(n)).transpose();
}

TEST(Streaming, StreamedModelEqualsTheInMemoryFit) {
  const Trajectories data = ChunkedData();
  const IdentifyResult r = Identify(data, Config(kLift));
  EXPECT_EQ(r.model.fit()["factorization"], "ldlt");
  EXPECT_EQ(r.model.fit()["theta"], "streamed in chunks of 1024 pairs");
  // 3 x 2599 pairs, none from the 2-sample episode (lag 1: one usable sample), 2 from the last.
  EXPECT_EQ(r.snapshots, 3 * 2598 + 2);
  // 1e-12: λ keeps cond(ΘᵀΘ/N + λI) below 1e4 (printed below); the two differ in summation
  // order and factorization only.
  EXPECT_LT(RelativeError(StackedAB(r.model), InMemoryFit(r.model, data, 1e-2)), 1e-12)
      << "cond " << r.condition_regularized;
}

TEST(Streaming, SameModelBytesForOneAndTwoThreads) {
  // 40 episodes of 1100 samples: 80 chunks, three waves of the chunk tree.
  std::mt19937_64 rng(8);
  const MatrixX A = RandomStable(3, rng), B = RandomMatrix(3, 2, rng);
  const Trajectories data = LinearData(A, B, 40, 1100, 4, 1e-2);
  nlohmann::json c = kLift;
  c["dictionary"][3]["dictionary"] = {{{"type", "monomials"}, {"degree", 2}}};
  const IdentifyConfig config = Config(c);
  std::string dump[2];
  for (int threads : {1, 2}) {
    tbb::task_arena arena(threads);
    arena.execute([&] { dump[threads - 1] = Identify(data, config).model.ToJson().dump(); });
  }
  EXPECT_EQ(dump[0], dump[1]);
}

// Σ |z₊ - A z - B φ|² over every pair, and per state through C, computed from the model alone.
void ExplicitResiduals(const KoopmanModel& model, const Trajectories& data, double* sse, VectorX* per_state) {
  const int d = model.delay();
  *sse = 0;
  *per_state = VectorX::Zero(model.state_dim());
  for (size_t e = 0; e < data.states.size(); ++e) {
    const MatrixX& X = data.states[e];
    for (long k = d; k + 1 < X.rows(); ++k) {
      const VectorX x_aug = model.AugmentState(X.topRows(k + 1));
      const VectorX r = model.Lift(model.AugmentState(X.topRows(k + 2))) - model.A() * model.Lift(x_aug) -
                        model.B() * model.InputFeatures(x_aug, data.inputs[e].row(k).transpose());
      *sse += r.squaredNorm();
      *per_state += (model.C() * r).cwiseAbs2();
    }
  }
}

// The residuals come from the normal equations when rounding cannot spoil them (no second pass)
// and equal the explicit sum; an exact fit, whose residual is all rounding, takes the second pass
// and still reports the explicit value.
TEST(Streaming, ResidualsFromTheNormalEquationsEqualTheExplicitSum) {
  const Trajectories data = ChunkedData();
  const IdentifyResult r = Identify(data, Config(kLift));
  EXPECT_EQ(r.model.fit()["residuals"].get<std::string>().rfind("from the normal equations", 0), 0u)
      << r.model.fit()["residuals"];
  double sse = 0;
  VectorX per_state;
  ExplicitResiduals(r.model, data, &sse, &per_state);
  const double pairs = static_cast<double>(r.snapshots);
  // 1e-9: the shortcut's own rounding bound is below 1e-7 of each sum (kResidualShortcutError),
  // and the two differ in summation order.
  EXPECT_NEAR(r.residual_rms, std::sqrt(sse / pairs), 1e-9 * r.residual_rms);
  for (long i = 0; i < per_state.size(); ++i)
    EXPECT_NEAR(r.residual_rms_per_state[i], std::sqrt(per_state[i] / pairs), 1e-9 * r.residual_rms_per_state[i]) << i;

  // Noise-free linear data and the identity lift: the fit is exact up to λ's tiny bias.
  std::mt19937_64 rng(21);
  const MatrixX A = RandomStable(3, rng, 0.9), B = RandomMatrix(3, 2, rng);
  const Trajectories exact = LinearData(A, B, 3, 500, 22, 0.0);
  const IdentifyResult x = Identify(exact, Config({{"method", "edmdc"},
                                                   {"dictionary", {{{"type", "identity"}}}},
                                                   {"regularization", {{"type", "ridge"}, {"lambda", 1e-14}}}}));
  EXPECT_EQ(x.model.fit()["residuals"].get<std::string>().rfind("a second pass over the pairs", 0), 0u)
      << x.model.fit()["residuals"];
  ExplicitResiduals(x.model, exact, &sse, &per_state);
  EXPECT_LT(x.residual_rms, 1e-8);
  EXPECT_NEAR(x.residual_rms, std::sqrt(sse / static_cast<double>(x.snapshots)), 1e-6 * x.residual_rms + 1e-15);
}

// A Gram near singular but a well-posed ridge problem: monomials to degree 5 of states that stay
// near 0, λ = 1e-12. auto keeps LDLT (no longer the COD of the stacked Θ), says why, checks its
// residual, and predicts held-out data as the COD does.
TEST(Streaming, AutoKeepsLdltOnAnIllConditionedRidgeAndPredictsAsTheCod) {
  std::mt19937_64 rng(14);
  const MatrixX A = RandomStable(2, rng, 0.9), B = RandomMatrix(2, 1, rng, 0.1);
  const Trajectories train = LinearData(A, B, 6, 400, 15, 1e-3), test = LinearData(A, B, 3, 400, 16, 1e-3);
  nlohmann::json c = {{"method", "edmdc"},
                      {"dictionary", {{{"type", "identity"}}, {{"type", "monomials"}, {"degree", 5}}}},
                      {"regularization", {{"type", "ridge"}, {"lambda", 1e-12}}}};
  const IdentifyResult ldlt = Identify(train, Config(c));
  ASSERT_GT(ldlt.condition_regularized, 1e6);
  EXPECT_EQ(ldlt.model.fit()["factorization"], "ldlt");
  EXPECT_EQ(ldlt.model.fit()["theta"], "streamed in chunks of 1024 pairs");
  EXPECT_NE(ldlt.model.fit()["factorization_reason"].get<std::string>().find("auto: cond"), std::string::npos);
  // A backward-stable solve: the normwise backward error is a few ε.
  EXPECT_LT(ldlt.model.fit()["solver_summary"]["relative_residual"].get<double>(), 1e-14);
  c["closed_form"] = {{"factorization", "cod"}};
  const IdentifyResult cod = Identify(train, Config(c));
  EXPECT_EQ(cod.model.fit()["factorization"], "cod");
  EXPECT_NE(cod.model.fit()["theta"].get<std::string>().find("held in memory: factorization cod"), std::string::npos);
  // 1e-6 and 1e-5: the residuals are the noise level, 1e-3, and the two solves differ by what
  // the Gram's rounding (ε cond) leaves in directions the data hardly resolve.
  EXPECT_LT(std::abs(ldlt.residual_rms - cod.residual_rms), 1e-6 * cod.residual_rms);
  const VectorX e1 = Validate(ldlt.model, test, 10).nrmse, e2 = Validate(cod.model, test, 10).nrmse;
  EXPECT_LT((e1 - e2).cwiseAbs().maxCoeff(), 1e-5 * e2.cwiseAbs().maxCoeff());
}

TEST(Streaming, SolvesThatHoldThetaStateTheirMemoryAndAreRefused) {
  std::mt19937_64 rng(3);
  const MatrixX A = RandomStable(2, rng), B = RandomMatrix(2, 1, rng);
  const Trajectories data = LinearData(A, B, 2, 500, 7);
  nlohmann::json c = {{"method", "edmdc"}, {"max_memory_gib", 1e-5}, {"closed_form", {{"factorization", "cod"}}}};
  // 3 regressors x 1000 samples x 24 bytes (Θ, its stacked copy, the COD's) = 72 kB > 10.5 kB.
  try {
    Identify(data, Config(c));
    ADD_FAILURE() << "cod over max_memory_gib was not refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("test.json: dictionary: 3 regressors x 1000 samples (all of Θ, for "
                                         "factorization cod) would need about 6.7"),
              std::string::npos)
        << e.what();
  }
  // The streamed solve of the same data holds a few partial normal equations and chunks only.
  c["closed_form"] = {{"factorization", "ldlt"}};
  c["max_memory_gib"] = 1e-3;
  EXPECT_NO_THROW(Identify(data, Config(c)));
}

}  // namespace
}  // namespace koopctl::koopman
