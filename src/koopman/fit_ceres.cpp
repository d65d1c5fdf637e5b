// Ceres fit: one independent problem per output row j of [A B], with one residual block per
// snapshot pair, r_k = y_{k,j} - θ_k · w_j, an optional robust loss, and the ridge term as one
// extra block sqrt(λ) w_j. Splitting by rows keeps the Jacobian at pairs x regressors instead
// of (pairs p) x (regressors p) for the joint problem.
#include <ceres/ceres.h>

#include <cmath>
#include <memory>
#include <sstream>

#include "fit.hpp"
#include "koopctl/core/error.hpp"

namespace koopctl::koopman::internal {
namespace {

// The residual of one snapshot pair for the current row. All blocks share `row`, so the same
// cost functions serve every row's problem (no re-allocation of 1e5+ objects per row).
class SnapshotResidual final : public ceres::CostFunction {
 public:
  SnapshotResidual(const double* theta, const double* target, int regressors, const int* row)
      : theta_(theta), target_(target), regressors_(regressors), row_(row) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(regressors);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const Eigen::Map<const VectorX> theta(theta_, regressors_), w(parameters[0], regressors_);
    residuals[0] = target_[*row_] - theta.dot(w);
    if (jacobians != nullptr && jacobians[0] != nullptr)
      Eigen::Map<VectorX>(jacobians[0], regressors_) = -theta;
    return true;
  }

 private:
  const double* theta_;
  const double* target_;
  int regressors_;
  const int* row_;
};

// sqrt(λ) w: the ridge penalty λ |w|² as residuals.
class RidgeResidual final : public ceres::CostFunction {
 public:
  RidgeResidual(int regressors, double lambda) : regressors_(regressors), sqrt_lambda_(std::sqrt(lambda)) {
    set_num_residuals(regressors);
    mutable_parameter_block_sizes()->push_back(regressors);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    Eigen::Map<VectorX>(residuals, regressors_) = sqrt_lambda_ * Eigen::Map<const VectorX>(parameters[0], regressors_);
    if (jacobians != nullptr && jacobians[0] != nullptr)
      Eigen::Map<MatrixX>(jacobians[0], regressors_, regressors_) = sqrt_lambda_ * MatrixX::Identity(regressors_, regressors_);
    return true;
  }

 private:
  int regressors_;
  double sqrt_lambda_;
};

ceres::LinearSolverType LinearSolver(const std::string& name) {
  if (name == "dense_qr") return ceres::DENSE_QR;
  if (name == "sparse_normal_cholesky") return ceres::SPARSE_NORMAL_CHOLESKY;
  return ceres::DENSE_NORMAL_CHOLESKY;
}

}  // namespace

FitOutput FitCeres(const Snapshots& s, const IdentifyConfig& config, double lambda_sum) {
  const int r = s.regressors();
  int row = 0;
  std::vector<std::unique_ptr<SnapshotResidual>> blocks;
  blocks.reserve(s.pairs);
  for (const auto& f : s.features)
    for (long k = 0; k + 1 < f.cols(); ++k) blocks.push_back(std::make_unique<SnapshotResidual>(&f(0, k), &f(0, k + 1), r, &row));
  RidgeResidual ridge(r, lambda_sum);
  std::unique_ptr<ceres::LossFunction> loss;
  if (config.loss.type == LossType::kHuber) loss = std::make_unique<ceres::HuberLoss>(config.loss.scale);
  if (config.loss.type == LossType::kCauchy) loss = std::make_unique<ceres::CauchyLoss>(config.loss.scale);

  ceres::Solver::Options options;
  options.linear_solver_type = LinearSolver(config.ceres.linear_solver);
  if (options.linear_solver_type == ceres::SPARSE_NORMAL_CHOLESKY &&
      !ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE))
    throw RunError(config.source + ": ceres.linear_solver: sparse_normal_cholesky needs SuiteSparse, not in this Ceres");
  options.max_num_iterations = config.ceres.max_iterations;
  options.num_threads = config.ceres.num_threads;
  options.function_tolerance = config.ceres.function_tolerance;
  options.gradient_tolerance = 1e-4 * config.ceres.function_tolerance;
  options.parameter_tolerance = 1e-12;
  options.max_num_consecutive_invalid_steps = 10;
  // The problem is linear (or convex, for Huber): a huge first trust region makes the first
  // Levenberg–Marquardt step the Gauss–Newton step.
  options.initial_trust_region_radius = 1e12;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;

  FitOutput out;
  out.W.setZero(r, s.p);
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  int total_iterations = 0, not_converged = 0;
  double total_seconds = 0;
  std::string last_report;
  // One problem serves every row: its residual blocks read the target of the current `row`, so
  // only the parameter block is reset between rows (building 1e5+ blocks once, not p times).
  VectorX w = VectorX::Zero(r);
  ceres::Problem problem(problem_options);
  for (const auto& block : blocks) problem.AddResidualBlock(block.get(), loss.get(), w.data());
  if (lambda_sum > 0) problem.AddResidualBlock(&ridge, nullptr, w.data());
  for (row = 0; row < s.p; ++row) {
    w.setZero();  // zero start: no closed-form hint, so the two solvers are independent
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    if (summary.termination_type == ceres::FAILURE || summary.termination_type == ceres::USER_FAILURE ||
        !summary.IsSolutionUsable()) {
      throw RunError(config.source + ": ceres fit of row " + std::to_string(row) + " failed: " + summary.message);
    }
    if (summary.termination_type != ceres::CONVERGENCE) ++not_converged;
    total_iterations += static_cast<int>(summary.iterations.size());
    total_seconds += summary.total_time_in_seconds;
    last_report = summary.BriefReport();
    out.W.col(row) = w;
  }
  out.converged = not_converged == 0;
  out.rank = r;
  std::ostringstream msg;
  msg << "ceres: " << s.p << " row problems x " << s.pairs << " residual blocks, " << total_iterations
      << " iterations, " << (out.converged ? "all converged" : std::to_string(not_converged) + " rows not converged");
  out.message = msg.str();
  out.summary = {{"rows", s.p}, {"iterations", total_iterations}, {"rows_not_converged", not_converged},
                 {"seconds", total_seconds}, {"linear_solver", config.ceres.linear_solver},
                 {"last_brief_report", last_report}};
  return out;
}

}  // namespace koopctl::koopman::internal
