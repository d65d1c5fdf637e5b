// Closed-form ridge / STLS fits and the DMD fit (truncated SVD).
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "fit.hpp"
#include "koopctl/core/error.hpp"

namespace koopctl::koopman::internal {
namespace {

// Stacks all pairs: Θ (pairs x R) and Y (pairs x p) into the top rows of theta and y, which are
// sized by the caller (the QR and SVD routes).
void Stack(const Snapshots& s, MatrixX* theta, MatrixX* y) {
  long row = 0;
  for (const auto& f : s.features) {
    const long t = f.cols() - 1;
    if (t <= 0) continue;
    theta->middleRows(row, t) = f.leftCols(t).transpose();
    y->middleRows(row, t) = f.block(0, 1, s.p, t).transpose();
    row += t;
  }
}

// The stacked least-squares system of the per-sample ridge problem, scaled: rows Θ D⁻¹/√N over
// rows √λ I, targets Y/√N over zeros, so |Y - ΘW|²/N + λ|W̃|² is its plain residual. Allocated
// once at its final size (a resize would hold two copies of Θ).
void StackScaled(const Snapshots& s, const VectorX& inv_scale, double lambda, MatrixX* theta, MatrixX* y) {
  const long r = s.regressors(), extra = lambda > 0 ? r : 0;
  theta->resize(s.pairs + extra, r);
  y->resize(s.pairs + extra, s.p);
  Stack(s, theta, y);
  const double root_n = std::sqrt(static_cast<double>(std::max(1L, s.pairs)));
  theta->topRows(s.pairs) = (theta->topRows(s.pairs) * inv_scale.asDiagonal()) / root_n;
  y->topRows(s.pairs) /= root_n;
  if (extra > 0) {
    theta->bottomRows(r) = std::sqrt(lambda) * MatrixX::Identity(r, r);
    y->bottomRows(r).setZero();
  }
}

// Normwise backward error of w for g w = h.
double BackwardError(const MatrixX& g, const MatrixX& h, const MatrixX& w) {
  return (h - g * w).norm() / std::max(1e-300, g.norm() * w.norm() + h.norm());
}
constexpr double kRefineAbove = 1e-14, kResidualLimit = 1e-10;

// The regularized Gram g = V Λ Vᵀ solved on the eigenvalues above τ = r ε λ_max, the rounding
// level of a computed Gram's eigenvalues: directions below it are not resolved by the data and
// get no coefficient (the minimum-norm answer, as a rank-revealing COD of Θ gives). Then one step
// of iterative refinement, and the relative residual |P(h - g w)| / (|g| |w| + |h|) on the kept
// subspace P as the check.
MatrixX EigSolve(const MatrixX& g, const MatrixX& h, FitOutput* out) {
  const Eigen::SelfAdjointEigenSolver<MatrixX> eig(g);
  KOOPCTL_DEMAND(eig.info() == Eigen::Success);
  const VectorX& ev = eig.eigenvalues();
  const MatrixX& V = eig.eigenvectors();
  const double top = std::max(0.0, ev.maxCoeff());
  const double tau = static_cast<double>(g.rows()) * std::numeric_limits<double>::epsilon() * top;
  VectorX inv = VectorX::Zero(ev.size());
  int rank = 0;
  for (long i = 0; i < ev.size(); ++i)
    if (ev[i] > tau) inv[i] = 1.0 / ev[i], ++rank;
  const long drop = ev.size() - rank;  // eigenvalues ascend: the dropped ones come first
  auto apply = [&](const MatrixX& b) -> MatrixX { return V * (inv.asDiagonal() * (V.transpose() * b)); };
  MatrixX w = apply(h);
  w += apply(h - g * w);
  const MatrixX kept = V.rightCols(rank).transpose() * (h - g * w);
  const double residual = kept.norm() / std::max(1e-300, top * w.norm() + h.norm());
  out->rank = rank;
  out->summary["eigenvalue_threshold"] = tau;
  out->summary["eigenvalues_dropped"] = drop;
  out->summary["relative_residual"] = residual;
  std::ostringstream msg;
  msg << "symmetric eigendecomposition of the regularized normal equations, rank " << rank << " of " << g.rows()
      << " (eigenvalues <= " << tau << " dropped), one refinement step, relative residual " << residual;
  out->message = msg.str();
  return w;
}

// Sequential thresholded least squares (Brunton et al. 2016), row by row on the (scaled,
// regularized) normal equations g w̃ = h: drop |w| < threshold (w in model units), refit the rest,
// until the support stops changing.
void Stls(const MatrixX& g, const MatrixX& h, const VectorX& inv_scale, const IdentifyConfig& config, FitOutput* out) {
  const int r = static_cast<int>(g.rows());
  int iterations_used = 0;
  for (long j = 0; j < out->W.cols(); ++j) {
    std::vector<int> support(r);
    for (int i = 0; i < r; ++i) support[i] = i;
    VectorX w = out->W.col(j);
    for (int it = 0; it < config.regularization.iterations; ++it) {
      std::vector<int> keep;
      for (int i : support)
        if (std::abs(w[i]) >= config.regularization.threshold.value_or(0)) keep.push_back(i);
      if (keep.size() == support.size() && it > 0) break;
      support = keep;
      w.setZero();
      if (support.empty()) break;
      const long k = static_cast<long>(support.size());
      MatrixX gs(k, k);
      VectorX hs(k);
      for (long a = 0; a < k; ++a) {
        hs[a] = h(support[a], j);
        for (long b = 0; b < k; ++b) gs(a, b) = g(support[a], support[b]);
      }
      const VectorX ws = gs.ldlt().solve(hs);
      for (long a = 0; a < k; ++a) w[support[a]] = ws[a] * inv_scale[support[a]];
      iterations_used = std::max(iterations_used, it + 1);
    }
    out->W.col(j) = w;
  }
  const long nonzero = (out->W.array() != 0).count();
  out->message += ", then STLS (" + std::to_string(nonzero) + " of " + std::to_string(out->W.size()) +
                  " coefficients kept)";
  out->summary["stls_nonzero"] = nonzero;
  out->summary["stls_iterations"] = iterations_used;
}

}  // namespace

VectorX RegressorScales(const VectorX& sum, const MatrixX& gram, long pairs) {
  const long r = gram.rows();
  const double n = static_cast<double>(std::max(1L, pairs));
  VectorX scale(r);
  for (long j = 0; j < r; ++j) {
    const double mean_square = gram(j, j) / n, mean = sum[j] / n;
    const double var = mean_square - mean * mean;
    // A (numerically) constant column has no spread: its rms stands in, and a zero column stays.
    scale[j] = var > 1e-12 * mean_square ? std::sqrt(var) : mean_square > 0 ? std::sqrt(mean_square) : 1.0;
  }
  return scale;
}

std::string NeedsAllOfTheta(const IdentifyConfig& config, double* bytes_per_entry) {
  *bytes_per_entry = 0;
  if (config.method == Method::kDmd) {
    *bytes_per_entry = 8.0 * 4;  // features, stacked Θ, U, the SVD's copy
    return "method dmd (its SVD)";
  }
  const bool robust = config.loss.type != LossType::kSquared;
  if (robust && config.loss.method.value_or(RobustMethod::kIrls) == RobustMethod::kLevenbergMarquardt) {
    *bytes_per_entry = 8.0 * 2.5;  // features, dense Jacobian, block overhead
    return "loss " + ToString(config.loss.type) + " by Levenberg-Marquardt (a residual block per pair)";
  }
  const Factorization f = config.closed_form.factorization;
  if (f == Factorization::kCod || f == Factorization::kQr) {
    *bytes_per_entry = 8.0 * 3;  // features, stacked Θ, the decomposition's copy
    return "factorization " + ToString(f);
  }
  if (robust) {
    *bytes_per_entry = 8.0 * 1.5;  // features, a chunk's weights and weighted copy per thread
    return "loss " + ToString(config.loss.type) + " by IRLS (reweights every pair each iteration)";
  }
  if (config.multi_step() || config.stability) {
    *bytes_per_entry = 8.0 * 1.5;  // features, rollouts of the windows
    return config.multi_step() ? "objective multi_step (rollouts over all windows)" : "stability (L-BFGS over all pairs)";
  }
  return "";
}

FitOutput FitClosedForm(const MatrixX& gram, const MatrixX& cross, long pairs, const IdentifyConfig& config,
                        double lambda_sum, const VectorX& scale, const Snapshots* s) {
  FitOutput out;
  const long r = gram.rows();
  const double n = static_cast<double>(std::max(1L, pairs));
  const double lambda = lambda_sum / n;  // per sample
  const VectorX inv_scale = scale.size() ? VectorX(scale.cwiseInverse()) : VectorX(VectorX::Ones(r));
  // Per-sample, scaled normal equations (ΘD⁻¹)ᵀ(ΘD⁻¹)/N + λI and (ΘD⁻¹)ᵀY/N.
  MatrixX g = inv_scale.asDiagonal() * gram * inv_scale.asDiagonal() / n;
  g.diagonal().array() += lambda;
  const MatrixX h = inv_scale.asDiagonal() * cross / n;
  const VectorX ev = Eigen::SelfAdjointEigenSolver<MatrixX>(g, Eigen::EigenvaluesOnly).eigenvalues();
  out.condition_regularized = ev[0] > 0 ? ev[ev.size() - 1] / ev[0] : INFINITY;
  Factorization f = config.closed_form.factorization;
  std::ostringstream why;
  why.precision(3);
  // Numerically singular: the smallest eigenvalue is within the rounding level of the largest.
  const bool singular = !(ev[0] > static_cast<double>(r) * std::numeric_limits<double>::epsilon() * ev[ev.size() - 1]);
  if (f == Factorization::kAuto) {
    // By the accuracy a solve buys, on the p x p matrix (no Θ needed). LDLT is backward stable
    // on ΘᵀΘ/N + λI and, with λ > 0, predicts as the COD of the stacked Θ does (held-out nrmse
    // equal to 1e-8 on the paper's data at cond 1e16; the coefficients differ in directions Θ
    // does not resolve); its residual is checked below. Unregularized and numerically singular,
    // the Gram has no unique solution: the rank-revealing eigendecomposition gives the
    // minimum-norm one.
    f = singular && !(lambda > 0) ? Factorization::kEig : Factorization::kLdlt;
    why << "auto: cond(ΘᵀΘ/N + λI) " << out.condition_regularized << ", λ " << lambda
        << (f == Factorization::kEig ? ": numerically singular and unregularized, minimum-norm solve"
                                     : ": LDLT with a residual check");
  } else {
    why << "asked for (closed_form.factorization)";
  }
  out.factorization = ToString(f);
  MatrixX w;
  if (f == Factorization::kLdlt) {
    // The LDLT of a semidefinite matrix tolerates an exactly rank-deficient Gram at λ = 0 no
    // better than any normal-equation method: auto takes the eigendecomposition then.
    Eigen::LDLT<MatrixX> ldlt(g);
    KOOPCTL_DEMAND(ldlt.info() == Eigen::Success);
    w = ldlt.solve(h);
    out.rank = static_cast<int>(r);
    out.message = "LDLT of the normal equations";
    // The check: normwise backward error |h - g w| / (|g| |w| + |h|), about ε for a stable
    // solve. Above kRefineAbove one step of iterative refinement; auto leaves a solve still
    // above kResidualLimit for the eigendecomposition.
    double residual = BackwardError(g, h, w);
    out.summary["relative_residual"] = residual;
    if (residual > kRefineAbove) {
      w += ldlt.solve(MatrixX(h - g * w));
      residual = BackwardError(g, h, w);
      out.summary["relative_residual_refined"] = residual;
      out.message += ", one refinement step";
    }
    if (residual > kResidualLimit && config.closed_form.factorization == Factorization::kAuto) {
      why << "; residual " << residual << " > " << kResidualLimit << ": eigendecomposition instead";
      f = Factorization::kEig;
      out.factorization = ToString(f);
    }
  }
  out.summary["factorization_reason"] = why.str();
  if (f == Factorization::kEig) {
    w = EigSolve(g, h, &out);
  } else if (f != Factorization::kLdlt) {
    KOOPCTL_DEMAND(s != nullptr);
    MatrixX theta, y;
    StackScaled(*s, inv_scale, lambda, &theta, &y);
    const double threshold = std::numeric_limits<double>::epsilon() * static_cast<double>(std::max(theta.rows(), theta.cols()));
    if (f == Factorization::kQr) {
      Eigen::ColPivHouseholderQR<MatrixX> qr(theta);
      w = qr.solve(y);
      out.rank = static_cast<int>(qr.rank());
      out.message = "column-pivoting QR of the stacked regressors";
    } else {
      Eigen::CompleteOrthogonalDecomposition<MatrixX> cod;
      cod.setThreshold(threshold);
      cod.compute(theta);
      w = cod.solve(y);
      out.rank = static_cast<int>(cod.rank());
      out.message = "complete orthogonal decomposition of the stacked regressors, rank " + std::to_string(out.rank) +
                    " of " + std::to_string(r);
    }
    out.summary["rank_threshold"] = threshold;
  }
  out.W = inv_scale.asDiagonal() * w;
  if (config.regularization.type == RegularizationType::kStls) Stls(g, h, inv_scale, config, &out);
  out.summary["factorization"] = out.factorization;
  return out;
}

int ChooseRank(const VectorX& sv, long rows, long cols, const IdentifyConfig& config) {
  const int full = static_cast<int>(sv.size());
  switch (config.rank.type) {
    case RankType::kFull: {
      // Numerical rank, as LAPACK's default threshold.
      const double tol = sv.size() ? sv[0] * std::max(rows, cols) * 1e-16 * 2 : 0;
      return std::max(1, static_cast<int>((sv.array() > tol).count()));
    }
    case RankType::kInteger: return std::min(config.rank.rank, full);
    case RankType::kEnergy: {
      const double total = sv.squaredNorm();
      double acc = 0;
      for (int r = 0; r < full; ++r) {
        acc += sv[r] * sv[r];
        if (acc >= config.rank.energy * total) return r + 1;
      }
      return full;
    }
    case RankType::kOptimal: {
      // Gavish & Donoho (2014), unknown noise level: τ = ω(β) median(σ), with the cubic fit
      // ω(β) ≈ 0.56β³ - 0.95β² + 1.82β + 1.43 of their eq. (5), β = aspect ratio <= 1.
      const double beta = static_cast<double>(std::min(rows, cols)) / std::max(rows, cols);
      const double omega = 0.56 * beta * beta * beta - 0.95 * beta * beta + 1.82 * beta + 1.43;
      std::vector<double> sorted(sv.data(), sv.data() + sv.size());
      std::sort(sorted.begin(), sorted.end());
      const size_t mid = sorted.size() / 2;
      const double median = sorted.size() % 2 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
      return std::max(1, static_cast<int>((sv.array() > omega * median).count()));
    }
  }
  return full;
}

FitOutput FitDmd(const Snapshots& s, const IdentifyConfig& config, double lambda_sum) {
  MatrixX theta(s.pairs, s.regressors()), y(s.pairs, s.p);
  Stack(s, &theta, &y);
  Eigen::BDCSVD<MatrixX> svd(theta, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const VectorX& sv = svd.singularValues();
  const int r = ChooseRank(sv, theta.rows(), theta.cols(), config);
  // W = V_r diag(s / (s² + λ)) U_r^T Y: the truncated pseudo-inverse (λ = 0) or its Tikhonov filter.
  VectorX filter(r);
  for (int i = 0; i < r; ++i) filter[i] = sv[i] > 0 ? sv[i] / (sv[i] * sv[i] + lambda_sum) : 0.0;
  FitOutput out;
  out.W = svd.matrixV().leftCols(r) * filter.asDiagonal() * (svd.matrixU().leftCols(r).transpose() * y);
  out.rank = r;
  out.message = "truncated SVD, rank " + std::to_string(r) + " of " + std::to_string(sv.size());
  std::vector<double> values(sv.data(), sv.data() + sv.size());
  out.summary["singular_values"] = values;
  return out;
}

}  // namespace koopctl::koopman::internal
