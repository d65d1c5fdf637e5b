#pragma once
// Synthetic data for the koopman tests. Every generator takes a seed.
#include <Eigen/Eigenvalues>

#include <random>

#include "koopctl/core/error.hpp"

#include "koopctl/koopman/koopman.hpp"

namespace koopctl::koopman::testing {

inline MatrixX RandomMatrix(long rows, long cols, std::mt19937_64& rng, double scale = 1.0) {
  std::normal_distribution<double> normal(0.0, scale);
  MatrixX m(rows, cols);
  for (long j = 0; j < cols; ++j)
    for (long i = 0; i < rows; ++i) m(i, j) = normal(rng);
  return m;
}

/// Random n x n matrix scaled to spectral radius `radius`.
inline MatrixX RandomStable(long n, std::mt19937_64& rng, double radius = 0.9) {
  MatrixX a = RandomMatrix(n, n, rng);
  const double rho = Eigen::EigenSolver<MatrixX>(a, false).eigenvalues().cwiseAbs().maxCoeff();
  return a * (radius / rho);
}

inline std::vector<std::string> Names(const std::string& prefix, long n) {
  std::vector<std::string> names;
  for (long i = 0; i < n; ++i) names.push_back(prefix + std::to_string(i + 1));
  return names;
}

/// Episodes of x+ = A x + B u (+ Gaussian process noise), x_0 and u_k standard normal.
inline Trajectories LinearData(const MatrixX& A, const MatrixX& B, int episodes, int samples, std::uint64_t seed,
                               double noise = 0.0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Trajectories data;
  data.dt = 0.01;
  data.state_names = Names("x", A.rows());
  data.input_names = Names("u", B.cols());
  data.source = "synthetic.csv";
  for (int e = 0; e < episodes; ++e) {
    MatrixX X(samples, A.rows()), U = RandomMatrix(samples, B.cols(), rng);
    X.row(0) = RandomMatrix(1, A.rows(), rng);
    for (int k = 0; k + 1 < samples; ++k) {
      X.row(k + 1) = (A * X.row(k).transpose() + B * U.row(k).transpose()).transpose();
      if (noise > 0)
        for (long i = 0; i < A.rows(); ++i) X(k + 1, i) += noise * normal(rng);
    }
    data.states.push_back(std::move(X));
    data.inputs.push_back(std::move(U));
  }
  return data;
}

inline IdentifyConfig Config(const nlohmann::json& j) { return IdentifyConfig::FromJson(j, "test.json"); }

inline double RelativeError(const MatrixX& a, const MatrixX& b) { return (a - b).norm() / b.norm(); }

}  // namespace koopctl::koopman::testing
