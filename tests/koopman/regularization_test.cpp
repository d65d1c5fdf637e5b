// Per-sample ridge λ, the rank-revealing solve and column scaling (issue 10, items 3 and 4).

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "test_data.hpp"

namespace koopctl::koopman {
namespace {

using testing::Config;
using testing::LinearData;
using testing::RandomMatrix;
using testing::RandomStable;
using testing::RelativeError;

Trajectories Repeated(const Trajectories& data, int copies) {
  Trajectories out = data;
  out.states.clear();
  out.inputs.clear();
  for (int c = 0; c < copies; ++c)
    for (size_t e = 0; e < data.states.size(); ++e) {
      out.states.push_back(data.states[e]);
      out.inputs.push_back(data.inputs[e]);
    }
  return out;
}

MatrixX Stacked(const IdentifyResult& r) {
  MatrixX ab(r.model.A().rows(), r.model.A().cols() + r.model.B().cols());
  ab << r.model.A(), r.model.B();
  return ab;
}

// λ per sample: ΘᵀΘ/N and ΘᵀY/N are the same for 1 and 4 copies of the data, so is the model.
TEST(Regularization, SameLambdaSameModelOnFourCopiesOfTheData) {
  std::mt19937_64 rng(31);
  const MatrixX A = RandomStable(3, rng), B = RandomMatrix(3, 2, rng);
  const Trajectories once = LinearData(A, B, 5, 80, 9, 1e-2);
  const Trajectories four = Repeated(once, 4);
  for (const char* factorization : {"ldlt", "cod"}) {
    SCOPED_TRACE(factorization);
    const nlohmann::json c = {{"method", "edmdc"},
                              {"dictionary", {{{"type", "identity"}}, {{"type", "trig"}, {"of", {"x1", "x2"}}}}},
                              {"regularization", {{"type", "ridge"}, {"lambda", 0.05}}},
                              {"closed_form", {{"factorization", factorization}}}};
    const auto r1 = Identify(once, Config(c)), r4 = Identify(four, Config(c));
    EXPECT_EQ(r4.snapshots, 4 * r1.snapshots);
    // 1e-12: the normal equations differ only in summation order (cond of the regularized Gram ~1e2).
    EXPECT_LT(RelativeError(Stacked(r4), Stacked(r1)), 1e-12);
    // λ this large visibly shrinks the fit: the check above is not vacuous.
    const auto free = Identify(once, Config({{"method", "edmdc"}, {"dictionary", c["dictionary"]}}));
    EXPECT_GT(RelativeError(Stacked(r1), Stacked(free)), 1e-3);
    // The absolute form is its own key: μ = λN gives the same model as λ.
    nlohmann::json a = c;
    a["regularization"] = {{"type", "ridge"}, {"lambda_absolute", 0.05 * static_cast<double>(r1.snapshots)}};
    EXPECT_LT(RelativeError(Stacked(Identify(once, Config(a))), Stacked(r1)), 1e-12);
  }
}

// Against the closed form of the per-sample ridge problem built here from the raw data:
// (XᵀX/N + λI) W = XᵀY/N with the identity lift, X = [x_k, u_k], Y = x_{k+1}.
TEST(Regularization, RidgeEqualsThePerSampleNormalEquations) {
  std::mt19937_64 rng(5);
  const MatrixX A = RandomStable(2, rng), B = RandomMatrix(2, 1, rng);
  const Trajectories data = LinearData(A, B, 3, 40, 4, 0.1);
  const double lambda = 0.3;
  MatrixX g = MatrixX::Zero(3, 3), h = MatrixX::Zero(3, 2);
  long n = 0;
  for (size_t e = 0; e < data.states.size(); ++e)
    for (long k = 0; k + 1 < data.states[e].rows(); ++k) {
      VectorX x(3);
      x << data.states[e].row(k).transpose(), data.inputs[e].row(k).transpose();
      g += x * x.transpose();
      h += x * data.states[e].row(k + 1);
      ++n;
    }
  const MatrixX w = (g / n + lambda * MatrixX::Identity(3, 3)).ldlt().solve(h / n);
  const auto r = Identify(data, Config({{"method", "edmdc"}, {"regularization", {{"type", "ridge"}, {"lambda", lambda}}}}));
  // 1e-12: a 3 x 3 system with cond ~ 10.
  EXPECT_LT(RelativeError(Stacked(r), MatrixX(w.transpose())), 1e-12);
  EXPECT_DOUBLE_EQ(r.lambda, lambda);
}

// Two identical lifted columns (identity and degree-1 monomials): ΘᵀΘ is exactly singular. The
// minimum-norm least-squares answer splits each coefficient evenly between the twins, so A's
// block on each copy is A/2. auto (λ = 0, numerically singular) must take the rank-revealing
// eigendecomposition of the Gram and say rank n + m; the COD of the stacked Θ gives the same.
TEST(Regularization, RankDeficientLiftGetsTheMinimumNormSolution) {
  std::mt19937_64 rng(12);
  const MatrixX A = RandomStable(3, rng), B = RandomMatrix(3, 2, rng);
  const Trajectories data = LinearData(A, B, 4, 60, 3);
  const auto r = Identify(data, Config({{"method", "edmdc"},
                                        {"dictionary", {{{"type", "identity"}}, {{"type", "monomials"}, {"degree", 1}}}},
                                        {"regularization", {{"type", "ridge"}, {"lambda", 0}}}}));
  ASSERT_EQ(r.model.lifted_dim(), 6);
  EXPECT_EQ(r.model.fit()["factorization"], "eig");
  EXPECT_EQ(r.effective_rank, 3 + 2);
  EXPECT_EQ(r.rank, 5);
  for (const char* factorization : {"auto", "cod"}) {
    SCOPED_TRACE(factorization);
    const auto f = factorization == std::string("auto")
                       ? r
                       : Identify(data, Config({{"method", "edmdc"},
                                                {"dictionary", {{{"type", "identity"}}, {{"type", "monomials"}, {"degree", 1}}}},
                                                {"regularization", {{"type", "ridge"}, {"lambda", 0}}},
                                                {"closed_form", {{"factorization", factorization}}}}));
    EXPECT_EQ(f.effective_rank, 3 + 2);
    // Rows of z+ for the first copy (the identity): [A/2, A/2] on z, B on u. 1e-9: exact data,
    // cond of the non-degenerate part ~ 10; the rank cut leaves rounding only.
    const MatrixX top = f.model.A().topRows(3);
    EXPECT_LT((top.leftCols(3) - A / 2).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((top.rightCols(3) - A / 2).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((f.model.B().topRows(3) - B).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT(f.residual_rms, 1e-9);
  }
}

// Standardization: without λ, least squares is invariant to column scaling (same model); with λ
// it is ridge on the scaled columns, i.e. (XᵀX/N + λD²) W = XᵀY/N with D the column std.
TEST(Regularization, StandardizeIsRidgeOnScaledColumnsAndStoredInTheModel) {
  std::mt19937_64 rng(77);
  const MatrixX A = RandomStable(2, rng), B = RandomMatrix(2, 1, rng);
  Trajectories data = LinearData(A, B, 3, 50, 6, 0.05);
  for (auto& u : data.inputs) u *= 100.0;  // inputs on another scale: scaling matters for λ
  const nlohmann::json plain = {{"method", "edmdc"}};
  nlohmann::json scaled = {{"method", "edmdc"}, {"scale", "standardize"}};
  // 1e-10: both are well-conditioned exact solves of the same least-squares problem.
  EXPECT_LT(RelativeError(Stacked(Identify(data, Config(scaled))), Stacked(Identify(data, Config(plain)))), 1e-10);

  const double lambda = 0.2;
  scaled["regularization"] = {{"type", "ridge"}, {"lambda", lambda}};
  const auto r = Identify(data, Config(scaled));
  MatrixX X(0, 3), Y(0, 2);
  for (size_t e = 0; e < data.states.size(); ++e) {
    const long t = data.states[e].rows() - 1;
    MatrixX block(t, 3);
    block << data.states[e].topRows(t), data.inputs[e].topRows(t);
    X.conservativeResize(X.rows() + t, 3);
    X.bottomRows(t) = block;
    Y.conservativeResize(Y.rows() + t, 2);
    Y.bottomRows(t) = data.states[e].bottomRows(t);
  }
  const double n = static_cast<double>(X.rows());
  const VectorX mean = X.colwise().mean();
  const VectorX std = ((X.rowwise() - mean.transpose()).colwise().squaredNorm() / n).cwiseSqrt();
  const MatrixX w = (X.transpose() * X / n + lambda * MatrixX(std.cwiseAbs2().asDiagonal())).ldlt().solve(X.transpose() * Y / n);
  // 1e-10: a 3 x 3 system with cond ~ 1e4 (inputs 100x the states).
  EXPECT_LT(RelativeError(Stacked(r), MatrixX(w.transpose())), 1e-10);
  const auto& factors = r.model.fit()["scale"]["factors"];
  ASSERT_EQ(factors.size(), 3u);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(factors[j].get<double>(), std[j], 1e-9 * std[j]);
  // Prediction is in original units: the saved model reproduces the fit it was identified with.
  const KoopmanModel loaded = KoopmanModel::FromJson(r.model.ToJson(), "m.json");
  EXPECT_EQ(loaded.A(), r.model.A());
}

TEST(Regularization, SummaryAndFitCarryTheDiagnostics) {
  std::mt19937_64 rng(3);
  const MatrixX A = RandomStable(2, rng), B = RandomMatrix(2, 1, rng);
  const Trajectories data = LinearData(A, B, 2, 30, 1, 1e-3);
  const auto r = Identify(data, Config({{"method", "edmdc"}, {"regularization", {{"type", "ridge"}, {"lambda", 1e-6}}}}));
  const std::string summary = r.Summary();
  for (const char* field : {"58 snapshot pairs", "3 regressors", "rank 3", "cond", "residual rms per state: x1",
                            "x2", "time:", "lift", "solve"})
    EXPECT_NE(summary.find(field), std::string::npos) << field << " in\n" << summary;
  const auto& fit = r.model.fit();
  for (const char* key : {"snapshots", "regressors", "rank", "effective_rank", "condition_number",
                          "residual_rms_per_state", "lambda", "lambda_absolute", "factorization"})
    EXPECT_TRUE(fit.contains(key)) << key;
  // Per-state residuals of this noisy linear data are about the noise level (1e-3).
  ASSERT_EQ(r.residual_rms_per_state.size(), 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_GT(r.residual_rms_per_state[i], 5e-4);
    EXPECT_LT(r.residual_rms_per_state[i], 2e-3);
  }
}

}  // namespace
}  // namespace koopctl::koopman
