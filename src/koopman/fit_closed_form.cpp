// Closed-form ridge / STLS fits and the DMD fit (truncated SVD).
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>

#include "fit.hpp"
#include "koopctl/core/error.hpp"

namespace koopctl::koopman::internal {
namespace {

// Stacks all pairs: Θ (pairs x R) and Y (pairs x p), for the QR and SVD routes.
void Stack(const Snapshots& s, MatrixX* theta, MatrixX* y) {
  theta->resize(s.pairs, s.regressors());
  y->resize(s.pairs, s.p);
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
// rows √λ I, targets Y/√N over zeros, so |Y - ΘW|²/N + λ|W̃|² is its plain residual.
void StackScaled(const Snapshots& s, const VectorX& inv_scale, double lambda, MatrixX* theta, MatrixX* y) {
  Stack(s, theta, y);
  const double root_n = std::sqrt(static_cast<double>(std::max(1L, s.pairs)));
  *theta = (*theta * inv_scale.asDiagonal()) / root_n;
  *y /= root_n;
  if (lambda > 0) {
    const long r = s.regressors();
    theta->conservativeResize(theta->rows() + r, Eigen::NoChange);
    y->conservativeResize(y->rows() + r, Eigen::NoChange);
    theta->bottomRows(r) = std::sqrt(lambda) * MatrixX::Identity(r, r);
    y->bottomRows(r).setZero();
  }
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

void NormalEquations(const Snapshots& s, MatrixX* gram, MatrixX* cross) {
  const int r = s.regressors();
  gram->setZero(r, r);
  cross->setZero(r, s.p);
  for (const auto& f : s.features) {
    const long t = f.cols() - 1;
    if (t <= 0) continue;
    // rankUpdate computes one triangle: half the flops of Θ^T Θ.
    gram->selfadjointView<Eigen::Lower>().rankUpdate(f.leftCols(t));
    cross->noalias() += f.leftCols(t) * f.block(0, 1, s.p, t).transpose();
  }
  *gram = gram->selfadjointView<Eigen::Lower>();
}

VectorX RegressorScales(const Snapshots& s, const MatrixX& gram) {
  const int r = s.regressors();
  const double n = static_cast<double>(std::max(1L, s.pairs));
  VectorX sum = VectorX::Zero(r);
  for (const auto& f : s.features)
    if (f.cols() > 1) sum += f.leftCols(f.cols() - 1).rowwise().sum();
  VectorX scale(r);
  for (int j = 0; j < r; ++j) {
    const double mean_square = gram(j, j) / n, mean = sum[j] / n;
    const double var = mean_square - mean * mean;
    // A (numerically) constant column has no spread: its rms stands in, and a zero column stays.
    scale[j] = var > 1e-12 * mean_square ? std::sqrt(var) : mean_square > 0 ? std::sqrt(mean_square) : 1.0;
  }
  return scale;
}

FitOutput FitClosedForm(const Snapshots& s, const MatrixX& gram, const MatrixX& cross, const IdentifyConfig& config,
                        double lambda_sum, const VectorX& scale) {
  FitOutput out;
  const long r = s.regressors();
  const double n = static_cast<double>(std::max(1L, s.pairs));
  const double lambda = lambda_sum / n;  // per sample
  const VectorX inv_scale = scale.size() ? VectorX(scale.cwiseInverse()) : VectorX(VectorX::Ones(r));
  // Per-sample, scaled normal equations (ΘD⁻¹)ᵀ(ΘD⁻¹)/N + λI and (ΘD⁻¹)ᵀY/N.
  MatrixX g = inv_scale.asDiagonal() * gram * inv_scale.asDiagonal() / n;
  g.diagonal().array() += lambda;
  const MatrixX h = inv_scale.asDiagonal() * cross / n;
  const VectorX ev = Eigen::SelfAdjointEigenSolver<MatrixX>(g, Eigen::EigenvaluesOnly).eigenvalues();
  out.condition_regularized = ev[0] > 0 ? ev[ev.size() - 1] / ev[0] : INFINITY;
  Factorization f = config.closed_form.factorization;
  if (f == Factorization::kAuto) f = out.condition_regularized <= kAutoConditionLimit ? Factorization::kLdlt : Factorization::kCod;
  out.factorization = ToString(f);
  MatrixX w;
  if (f == Factorization::kLdlt) {
    // The LDLT of a semidefinite matrix tolerates an exactly rank-deficient Gram at λ = 0 no
    // better than any normal-equation method: auto leaves for the COD then.
    Eigen::LDLT<MatrixX> ldlt(g);
    KOOPCTL_DEMAND(ldlt.info() == Eigen::Success);
    w = ldlt.solve(h);
    out.rank = static_cast<int>(r);
    out.message = "LDLT of the normal equations";
  } else {
    MatrixX theta, y;
    StackScaled(s, inv_scale, lambda, &theta, &y);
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
  MatrixX theta, y;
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
