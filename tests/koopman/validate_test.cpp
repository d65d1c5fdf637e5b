#include <gtest/gtest.h>

#include <cmath>

#include "test_data.hpp"

namespace koopctl::koopman {
namespace {

using testing::Config;

// 8a. Exactly linear data, exactly identified: the N-step error is rounding only.
TEST(Validate, ExactlyLinearSystemHasZeroError) {
  std::mt19937_64 rng(5);
  const MatrixX A = testing::RandomStable(3, rng), B = testing::RandomMatrix(3, 2, rng);
  const Trajectories data = testing::LinearData(A, B, 3, 80, 6);
  const auto model = Identify(data, Config({{"method", "edmdc"}})).model;
  const auto v = Validate(model, data, 10);
  EXPECT_EQ(v.windows, 3 * (80 - 10));
  EXPECT_EQ(v.names, data.state_names);
  EXPECT_LT(v.nrmse.maxCoeff(), 1e-10);  // fit error ~1e-13, grown at most ~10x over 10 steps
  EXPECT_EQ(v.ToJson().at("horizon"), 10);
}

// 8b. A model with a known constant bias b: z = [x, 1], x+ = a x + c u + b. Against data with no
// bias, the N-step error is b (1 + a + ... + a^(N-1)) for every window, whatever x and u.
TEST(Validate, KnownBiasGivesTheComputedError) {
  const double a = 0.9, c = 0.5, b = 0.01;
  const int N = 5;
  const Trajectories data = testing::LinearData(MatrixX::Constant(1, 1, a), MatrixX::Constant(1, 1, c), 2, 60, 3);
  const KoopmanModel model(Method::kEdmdc, data.dt, data.state_names, data.input_names,
                           DictionaryList{{{IdentitySpec{}}, {ConstantSpec{}}}},
                           (MatrixX(2, 2) << a, b, 0, 1).finished(), (MatrixX(2, 1) << c, 0).finished(),
                           (MatrixX(1, 2) << 1, 0).finished());
  const auto v = Validate(model, data, N);
  const double expected_rmse = b * (1 - std::pow(a, N)) / (1 - a);
  double sum = 0, sum2 = 0, count = 0;
  for (const auto& X : data.states)
    for (long k = 0; k < X.rows(); ++k) sum += X(k, 0), sum2 += X(k, 0) * X(k, 0), ++count;
  const double std = std::sqrt(sum2 / count - (sum / count) * (sum / count));
  // 1e-12: the error is the same constant in every window, up to rounding of O(1) states.
  EXPECT_NEAR(v.rmse[0], expected_rmse, 1e-12);
  EXPECT_NEAR(v.nrmse[0], expected_rmse / std, 1e-11);
  EXPECT_EQ(v.windows, 2 * (60 - N));
}

TEST(Validate, RefusesBadHorizons) {
  const Trajectories data = testing::LinearData(MatrixX::Constant(1, 1, 0.5), MatrixX::Constant(1, 1, 1), 1, 10, 3);
  const auto model = Identify(data, Config({{"method", "edmdc"}})).model;
  EXPECT_THROW(Validate(model, data, 0), InputError);
  EXPECT_THROW(Validate(model, data, 10), InputError);
}

}  // namespace
}  // namespace koopctl::koopman
