// The L-BFGS fits: objectives, the free parametrization and the Ceres driver (fit_lbfgs.hpp).
#include "fit_lbfgs.hpp"

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

#include "koopctl/core/error.hpp"
#include "koopctl/koopman/dictionary.hpp"

namespace koopctl::koopman::internal {

double Ridge(const MatrixX& A, const MatrixX& B, const VectorX& d, double lambda, MatrixX* dA, MatrixX* dB) {
  const long p = A.cols();
  const VectorX d2 = d.cwiseAbs2();
  const double cost = lambda * (A.colwise().squaredNorm().dot(d2.head(p).transpose()) +
                                B.colwise().squaredNorm().dot(d2.tail(B.cols()).transpose()));
  if (dA) *dA += 2 * lambda * A * d2.head(p).asDiagonal();
  if (dB) *dB += 2 * lambda * B * d2.tail(B.cols()).asDiagonal();
  return cost;
}

bool OneStepObjective::Evaluate(const MatrixX& A, const MatrixX& B, double* cost, MatrixX* dA, MatrixX* dB) const {
  MatrixX delta(w_star_.rows(), w_star_.cols());
  delta.topRows(p_) = A.transpose();
  delta.bottomRows(delta.rows() - p_) = B.transpose();
  delta -= w_star_;
  const MatrixX qd = q_ * delta;
  *cost = j_star_ + (delta.array() * qd.array()).sum();
  if (dA) *dA = 2 * qd.topRows(p_).transpose();
  if (dB) *dB = 2 * qd.bottomRows(qd.rows() - p_).transpose();
  return std::isfinite(*cost);
}

Windows MakeWindows(const Snapshots& s, int horizon, int stride) {
  Windows w;
  w.horizon = horizon;
  for (size_t e = 0; e < s.features.size(); ++e)
    for (long k = 0; k + horizon < s.features[e].cols(); k += stride) w.starts.emplace_back(static_cast<int>(e), k);
  return w;
}

MultiStepObjective::MultiStepObjective(const Snapshots& s, const std::vector<MatrixX>& states, int delay,
                                       Windows windows, MatrixX C, MatrixX weights, VectorX d, double lambda,
                                       const Dictionary* input_lift)
    : s_(s), states_(states), delay_(delay), windows_(std::move(windows)), C_(std::move(C)),
      weights_(std::move(weights)), d_(std::move(d)), lambda_(lambda),
      input_lift_(input_lift && input_lift->size() > 0 ? input_lift : nullptr) {
  KOOPCTL_DEMAND(fed_back() <= s_.q);
  // A chunk holds ẑ and φ of its windows at every step: keep that near 16 MB, so chunks fit in
  // cache-sized pieces and the thread count never changes how windows are grouped.
  const double per_window = 8.0 * (windows_.horizon + 1) * (s_.p + s_.q);
  chunk_ = std::max(32L, static_cast<long>(16e6 / per_window));
}

int MultiStepObjective::fed_back() const { return input_lift_ ? input_lift_->size() : 0; }

void MultiStepObjective::FeedBack(const MatrixX& z, MatrixX* phi) const {
  const int r = fed_back(), inputs = s_.q - r;
  const MatrixX x = C_ * z;
  for (long j = 0; j < z.cols(); ++j)
    input_lift_->DoLift(x.col(j).data(), phi->col(j).data(), phi->col(j).data() + inputs);
}

MatrixX MultiStepObjective::FeedBackAdjoint(const MatrixX& z, const MatrixX& phi, const MatrixX& B,
                                            const MatrixX& lambda) const {
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int r = fed_back(), n = static_cast<int>(C_.rows());
  const MatrixX x = C_ * z, bl = B.rightCols(r).transpose() * lambda;
  MatrixX v(n, z.cols());
  RowMajor jac(r, n);
  for (long j = 0; j < z.cols(); ++j) {
    KOOPCTL_DEMAND(input_lift_->DoJacobian(x.col(j).data(), phi.col(j).data(), jac.data()));
    v.col(j).noalias() = jac.transpose() * bl.col(j);
  }
  return C_.transpose() * v;
}

double MultiStepObjective::Chunk(long chunk, const MatrixX& A, const MatrixX& B, MatrixX* dA, MatrixX* dB,
                                 MatrixX* mse) const {
  const int H = windows_.horizon, p = s_.p, q = s_.q, n = static_cast<int>(C_.rows());
  const long first = chunk * chunk_, m = std::min(chunk_, windows() - first);
  std::vector<MatrixX> z(H + 1, MatrixX(p, m)), phi(H, MatrixX(q, m));
  for (long j = 0; j < m; ++j) {
    const auto [e, k] = windows_.starts[first + j];
    const MatrixX& f = s_.features[e];
    z[0].col(j) = f.col(k).head(p);
    for (int h = 0; h < H; ++h) phi[h].col(j) = f.col(k + h).tail(q);
  }
  for (int h = 1; h <= H; ++h) {
    if (input_lift_) FeedBack(z[h - 1], &phi[h - 1]);
    z[h].noalias() = A * z[h - 1];
    if (q > 0) z[h].noalias() += B * phi[h - 1];
  }
  // An overflowed rollout has no cost; its per-horizon MSE keeps the finite early steps (the
  // weights' raw material), the later ones go non-finite on their own.
  if (!z[H].allFinite() && !mse) return std::numeric_limits<double>::infinity();
  // Backward: the error at each step, the cost and, for the gradient, the adjoint Λ.
  const double g_scale = -2.0 / (static_cast<double>(windows()) * H);
  double cost = 0;
  MatrixX lambda = MatrixX::Zero(p, m), x(n, m);
  for (int h = H; h >= 1; --h) {
    for (long j = 0; j < m; ++j) {
      const auto [e, k] = windows_.starts[first + j];
      x.col(j) = states_[e].row(delay_ + k + h).transpose();
    }
    const MatrixX err = x - C_ * z[h];
    const MatrixX weighted = weights_.row(h - 1).transpose().asDiagonal() * err;
    cost += (weighted.array() * err.array()).sum();
    if (mse) mse->row(h - 1) += err.rowwise().squaredNorm().transpose();
    if (!dA) continue;
    // Λ_{h+1} -> Λ_h (Λ_{H+1} = 0): through A, and through φ_h = φ(C ẑ_h, u) when fed back.
    if (h < H) {
      MatrixX next = A.transpose() * lambda;
      if (input_lift_) next += FeedBackAdjoint(z[h], phi[h], B, lambda);
      lambda = std::move(next);
    }
    lambda.noalias() += g_scale * (C_.transpose() * weighted);
    dA->noalias() += lambda * z[h - 1].transpose();
    if (q > 0) dB->noalias() += lambda * phi[h - 1].transpose();
  }
  return cost;
}

bool MultiStepObjective::Evaluate(const MatrixX& A, const MatrixX& B, double* cost, MatrixX* dA, MatrixX* dB) const {
  const long chunks = (windows() + chunk_ - 1) / chunk_;
  std::vector<double> costs(chunks);
  std::vector<MatrixX> da(dA ? chunks : 0), db(dA ? chunks : 0);
  tbb::parallel_for(0L, chunks, [&](long c) {
    if (dA) da[c].setZero(A.rows(), A.cols()), db[c].setZero(B.rows(), B.cols());
    costs[c] = Chunk(c, A, B, dA ? &da[c] : nullptr, dA ? &db[c] : nullptr, nullptr);
  });
  // Summed in chunk order: the same bits for any thread count.
  const double scale = 1.0 / (static_cast<double>(windows()) * windows_.horizon);
  double total = 0;
  if (dA) dA->setZero(A.rows(), A.cols()), dB->setZero(B.rows(), B.cols());
  for (long c = 0; c < chunks; ++c) {
    total += costs[c];
    if (dA) *dA += da[c], *dB += db[c];
  }
  *cost = scale * total + Ridge(A, B, d_, lambda_, dA, dB);
  return std::isfinite(*cost);
}

MatrixX MultiStepObjective::HorizonMse(const MatrixX& A, const MatrixX& B) const {
  const long chunks = (windows() + chunk_ - 1) / chunk_;
  std::vector<MatrixX> parts(chunks);
  tbb::parallel_for(0L, chunks, [&](long c) {
    parts[c].setZero(windows_.horizon, C_.rows());
    Chunk(c, A, B, nullptr, nullptr, &parts[c]);
  });
  MatrixX mse = MatrixX::Zero(windows_.horizon, C_.rows());
  for (const auto& part : parts) mse += part;
  return mse / static_cast<double>(windows());
}

MatrixX HorizonWeights(const MatrixX& mse, const VectorX& variance, HorizonWeighting weighting) {
  MatrixX w(mse.rows(), mse.cols());
  for (long i = 0; i < mse.cols(); ++i) {
    // A constant state has no spread to normalize by: weigh it as one unit.
    const double var = variance[i] > 0 ? variance[i] : 1.0;
    for (long h = 0; h < mse.rows(); ++h) {
      // Capped at the variance (nrmse 1, the mean's error): a horizon where the one-step model
      // overflows or does worse than the mean gets the uniform weight, not a vanishing one. The
      // floor keeps an exact fit (MSE 0) from an infinite weight.
      double e = std::isfinite(mse(h, i)) ? std::min(mse(h, i), var) : var;
      e = std::max(e, 1e-12 * var);
      switch (weighting) {
        case HorizonWeighting::kUniform: w(h, i) = 1.0 / var; break;
        case HorizonWeighting::kBalanced: w(h, i) = 1.0 / std::sqrt(var * e); break;
        case HorizonWeighting::kOneStepNormalized: w(h, i) = 1.0 / e; break;
      }
    }
  }
  return w;
}

bool Parametrization::Evaluate(const double* x, double* cost, double* gradient) const {
  MatrixX A, B, dA, dB;
  ToModel(x, &A, &B);
  if (!objective_->Evaluate(A, B, cost, gradient ? &dA : nullptr, gradient ? &dB : nullptr)) return false;
  if (gradient) Pullback(x, dA, dB, gradient);
  return true;
}

void FreeParametrization::ToModel(const double* x, MatrixX* A, MatrixX* B) const {
  *A = Eigen::Map<const MatrixX>(x, p_, p_) * d_.head(p_).cwiseInverse().asDiagonal();
  *B = Eigen::Map<const MatrixX>(x + p_ * p_, p_, q_) * d_.tail(q_).cwiseInverse().asDiagonal();
}

std::vector<double> FreeParametrization::FromModel(const MatrixX& A, const MatrixX& B) const {
  std::vector<double> x(NumParameters());
  Eigen::Map<MatrixX>(x.data(), p_, p_) = A * d_.head(p_).asDiagonal();
  Eigen::Map<MatrixX>(x.data() + p_ * p_, p_, q_) = B * d_.tail(q_).asDiagonal();
  return x;
}

void FreeParametrization::Pullback(const double*, const MatrixX& dA, const MatrixX& dB, double* gradient) const {
  Eigen::Map<MatrixX>(gradient, p_, p_) = dA * d_.head(p_).cwiseInverse().asDiagonal();
  Eigen::Map<MatrixX>(gradient + p_ * p_, p_, q_) = dB * d_.tail(q_).cwiseInverse().asDiagonal();
}

nlohmann::json LbfgsReport::ToJson() const {
  return {{"initial_objective", initial_cost}, {"final_objective", final_cost}, {"iterations", iterations},
          {"termination", termination}, {"converged", converged}, {"gradient_max_norm", gradient_max_norm},
          {"message", message}};
}

namespace {

class Borrowed final : public ceres::FirstOrderFunction {
 public:
  explicit Borrowed(const ceres::FirstOrderFunction* f) : f_(f) {}
  bool Evaluate(const double* x, double* cost, double* gradient) const override {
    return f_->Evaluate(x, cost, gradient);
  }
  int NumParameters() const override { return f_->NumParameters(); }

 private:
  const ceres::FirstOrderFunction* f_;
};

}  // namespace

LbfgsReport MinimizeLbfgs(Parametrization* f, std::vector<double>* x, const LbfgsOptions& options,
                          const std::string& where) {
  double start = 0;
  if (!f->Evaluate(x->data(), &start, nullptr))
    throw RunError(where + ": the L-BFGS fit's start has a non-finite objective (a rollout overflowed)");
  ceres::GradientProblemSolver::Options o;
  o.line_search_direction_type = ceres::LBFGS;
  o.max_num_iterations = options.max_iterations;
  o.function_tolerance = options.function_tolerance;
  o.gradient_tolerance = options.gradient_tolerance;
  o.parameter_tolerance = 1e-14;  // stop on the objective or the gradient, not on small steps
  o.max_lbfgs_rank = options.max_lbfgs_rank;
  // Scales the initial inverse Hessian by the newest curvature pair (Nocedal & Wright eq. 7.20)
  // instead of the identity: the objectives here are badly scaled across parameters (weights
  // 1/MSE span ~1e10), and with the identity each restart's first step is mis-sized.
  o.use_approximate_eigenvalue_bfgs_scaling = true;
  // Rollouts near overflow make the objective steep in a few directions: let the line search
  // contract far below Ceres' default floor (1e-9 on |step|∞) before it gives up.
  o.min_line_search_step_size = 1e-20;
  o.max_num_line_search_step_size_iterations = 60;
  o.logging_type = ceres::SILENT;
  // GradientProblem owns (and deletes) its function: give it a forwarder, so that the caller keeps
  // `f` to map the result back.
  ceres::GradientProblem problem(new Borrowed(f));
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(o, problem, x->data(), &summary);
  LbfgsReport r;
  r.initial_cost = summary.initial_cost;
  r.final_cost = summary.final_cost;
  r.iterations = summary.iterations.empty() ? 0 : summary.iterations.back().iteration;
  r.gradient_max_norm = summary.iterations.empty() ? 0 : summary.iterations.back().gradient_max_norm;
  r.termination = ceres::TerminationTypeToString(summary.termination_type);
  r.converged = summary.termination_type == ceres::CONVERGENCE;
  r.message = summary.message;
  // Ceres reports a line search that took no step as CONVERGENCE by the parameter tolerance; away
  // from a stationary point that is a stall, not convergence.
  if (r.converged && r.final_cost >= r.initial_cost && r.gradient_max_norm > options.gradient_tolerance) {
    r.converged = false;
    r.message += " (no step decreased the objective: stalled, not converged)";
  }
  if (!summary.IsSolutionUsable()) throw RunError(where + ": the L-BFGS fit failed: " + summary.message);
  return r;
}

double SpectralRadius(const MatrixX& A) {
  if (A.size() == 0) return 0;
  return Eigen::EigenSolver<MatrixX>(A, false).eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace koopctl::koopman::internal
