// Robust one-step fits by iteratively reweighted least squares (fit.hpp FitIrls). The objective
// is Ceres' robust least squares, Σ_k ρ(s_k) + λ_sum |W|², with s_k = |r_k|² of the whole residual
// vector of pair k (weights "snapshot") or s_kj = r_kj² per entry ("entry"). Its stationarity
// condition Σ_k ρ'(s_k) θ_k r_kᵀ = λ_sum W is the weighted normal equations
// (Σ_k w_k θ_k θ_kᵀ + λ_sum I) W = Σ_k w_k θ_k z_{k+1}ᵀ at w_k = ρ'(s_k); solving them with the
// weights of the previous W is a majorize-minimize step for the concave ρ of Huber and Cauchy, so
// the objective never rises (Holland & Welsch 1977). The first iteration forms the weighted Gram as
// one product over chunks of pairs, the chunks on oneTBB and summed in their fixed order; later
// ones add Δw θ θᵀ of the pairs whose weight moved (WeightedSums).
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "fit.hpp"
#include "koopctl/core/error.hpp"

namespace koopctl::koopman::internal {
namespace {

struct Chunk {
  int episode;
  long first, count;  ///< pairs first .. first + count - 1 of the episode
};

std::vector<Chunk> Chunks(const Snapshots& s) {
  constexpr long kPairs = 8192;  // fixed, so the sums do not depend on the thread count
  std::vector<Chunk> out;
  for (size_t e = 0; e < s.features.size(); ++e)
    for (long k = 0; k + 1 < s.features[e].cols(); k += kPairs)
      out.push_back({static_cast<int>(e), k, std::min(kPairs, s.features[e].cols() - 1 - k)});
  return out;
}

// ρ(s) and ρ'(s) of Ceres' HuberLoss and CauchyLoss with scale b.
double Rho(LossType type, double b, double s) {
  if (type == LossType::kHuber) return s <= b * b ? s : 2 * b * std::sqrt(s) - b * b;
  return b * b * std::log1p(s / (b * b));
}
double RhoPrime(LossType type, double b, double s) {
  if (type == LossType::kHuber) return s <= b * b ? 1.0 : b / std::sqrt(s);
  return 1.0 / (1.0 + s / (b * b));
}

// The weights of W (pairs x 1 for snapshot weights, pairs x p per entry) per chunk, and the
// objective Σ ρ.
double Weights(const Snapshots& s, const std::vector<Chunk>& chunks, const MatrixX& W, const LossOptions& loss,
               bool per_entry, std::vector<MatrixX>* weights) {
  std::vector<double> rho(chunks.size());
  weights->resize(chunks.size());
  tbb::parallel_for(size_t{0}, chunks.size(), [&](size_t c) {
    const Chunk& ch = chunks[c];
    const MatrixX& f = s.features[ch.episode];
    const MatrixX r = f.block(0, ch.first + 1, s.p, ch.count) - W.transpose() * f.middleCols(ch.first, ch.count);
    const MatrixX sq = per_entry ? MatrixX(r.cwiseAbs2().transpose()) : MatrixX(r.colwise().squaredNorm().transpose());
    (*weights)[c] = sq.unaryExpr([&](double v) { return RhoPrime(loss.type, loss.scale, v); });
    rho[c] = sq.unaryExpr([&](double v) { return Rho(loss.type, loss.scale, v); }).sum();
  });
  double total = 0;
  for (double v : rho) total += v;
  return total;
}

// The weighted normal sums Σ_k w_k θ_k θ_kᵀ and Σ_k w_k θ_k yᵀ of one weight column, and the
// weights they hold (per chunk). Huber's weight is exactly 1 on every residual inside its scale,
// so between iterations only the pairs outside it change weight: the sums are updated by those
// pairs' Δw θ θᵀ instead of being re-formed (Cauchy's weights all move: it re-forms them).
struct WeightedSums {
  MatrixX gram, cross;
  std::vector<VectorX> weights;
  bool valid = false;
};

// Re-forms or updates `sums` to the weights of column `column` for the output rows `rows`.
void UpdateSums(const Snapshots& s, const std::vector<Chunk>& chunks, const std::vector<MatrixX>& weights,
                long column, const std::vector<long>& rows, WeightedSums* sums) {
  const long r = s.regressors(), nrows = static_cast<long>(rows.size());
  auto targets = [&](const MatrixX& f, long first, const std::vector<long>& cols) {
    MatrixX y(static_cast<long>(cols.size()), nrows);
    for (size_t i = 0; i < cols.size(); ++i)
      for (long j = 0; j < nrows; ++j) y(static_cast<long>(i), j) = f(rows[j], first + cols[i] + 1);
    return y;
  };
  long changed = 0, pairs = 0;
  std::vector<std::vector<long>> moved(chunks.size());
  if (sums->valid) {
    for (size_t c = 0; c < chunks.size(); ++c) {
      const auto w = weights[c].col(column);
      for (long k = 0; k < chunks[c].count; ++k)
        if (w[k] != sums->weights[c][k]) moved[c].push_back(k);
      changed += static_cast<long>(moved[c].size());
      pairs += chunks[c].count;
    }
  }
  std::vector<MatrixX> grams(chunks.size()), crosses(chunks.size());
  // Past half the pairs an update costs more than re-forming (and rounds more).
  const bool update = sums->valid && 2 * changed <= pairs;
  tbb::parallel_for(size_t{0}, chunks.size(), [&](size_t c) {
    const Chunk& ch = chunks[c];
    const MatrixX& f = s.features[ch.episode];
    const auto w = weights[c].col(column);
    if (update) {
      const std::vector<long>& k = moved[c];
      if (k.empty()) return;
      MatrixX theta(r, static_cast<long>(k.size()));
      VectorX dw(static_cast<long>(k.size()));
      for (size_t i = 0; i < k.size(); ++i) {
        theta.col(static_cast<long>(i)) = f.col(ch.first + k[i]);
        dw[static_cast<long>(i)] = w[k[i]] - sums->weights[c][k[i]];
      }
      const MatrixX weighted = theta * dw.asDiagonal();
      grams[c] = weighted * theta.transpose();
      crosses[c] = weighted * targets(f, ch.first, k);
      return;
    }
    const MatrixX theta = f.middleCols(ch.first, ch.count) * w.cwiseSqrt().asDiagonal();
    grams[c].setZero(r, r);
    grams[c].selfadjointView<Eigen::Lower>().rankUpdate(theta);
    MatrixX y(ch.count, nrows);
    for (long j = 0; j < nrows; ++j) y.col(j) = f.row(rows[j]).segment(ch.first + 1, ch.count).transpose();
    crosses[c] = theta * (w.cwiseSqrt().asDiagonal() * y);
  });
  if (!update) sums->gram = MatrixX::Zero(r, r), sums->cross = MatrixX::Zero(r, nrows);
  // Summed in chunk order: the same bits for any thread count.
  MatrixX lower = MatrixX::Zero(r, r);
  for (size_t c = 0; c < chunks.size(); ++c) {
    if (grams[c].size() == 0) continue;
    (update ? sums->gram : lower) += grams[c];
    sums->cross += crosses[c];
  }
  if (!update) sums->gram = lower.selfadjointView<Eigen::Lower>();
  sums->weights.resize(chunks.size());
  for (size_t c = 0; c < chunks.size(); ++c) sums->weights[c] = weights[c].col(column);
  sums->valid = true;
}

// Solves the weighted normal equations for the output rows in `rows` sharing one weight column
// `column` of every chunk's weights (0 for snapshot weights), from the sums kept in `sums`.
void WeightedSolve(const Snapshots& s, const std::vector<Chunk>& chunks, const std::vector<MatrixX>& weights,
                   long column, double lambda_sum, const std::vector<long>& rows, WeightedSums* sums, MatrixX* W) {
  UpdateSums(s, chunks, weights, column, rows, sums);
  MatrixX gram = sums->gram;
  gram.diagonal().array() += lambda_sum;
  const MatrixX w = gram.ldlt().solve(sums->cross);
  for (size_t j = 0; j < rows.size(); ++j) W->col(rows[j]) = w.col(j);
}

}  // namespace

FitOutput FitIrls(const Snapshots& s, const IdentifyConfig& config, double lambda_sum, FitOutput start) {
  const bool per_entry = config.loss.weights.value_or(RobustWeights::kSnapshot) == RobustWeights::kEntry;
  const std::vector<Chunk> chunks = Chunks(s);
  FitOutput out = std::move(start);
  std::vector<MatrixX> weights;
  double objective = Weights(s, chunks, out.W, config.loss, per_entry, &weights) + lambda_sum * out.W.squaredNorm();
  const double initial = objective;
  int it = 0;
  bool converged = false;
  std::vector<long> all(s.p);
  for (long j = 0; j < s.p; ++j) all[j] = j;
  std::vector<WeightedSums> sums(per_entry ? s.p : 1);
  for (; it < config.ceres.max_iterations && !converged; ++it) {
    if (per_entry) {
      // One weighted Gram per output row: rows are independent problems, run side by side.
      tbb::parallel_for(0L, static_cast<long>(s.p), [&](long j) {
        tbb::this_task_arena::isolate([&] { WeightedSolve(s, chunks, weights, j, lambda_sum, {j}, &sums[j], &out.W); });
      });
    } else {
      WeightedSolve(s, chunks, weights, 0, lambda_sum, all, &sums[0], &out.W);
    }
    const double next = Weights(s, chunks, out.W, config.loss, per_entry, &weights) + lambda_sum * out.W.squaredNorm();
    // IRLS converges linearly: 1e-10 relative is reached in tens of iterations, where 1e-12 (the
    // Levenberg–Marquardt default) would spend a hundred on rounding-sized changes.
    const double tol = std::max(config.ceres.function_tolerance, 1e-10);
    converged = std::abs(objective - next) <= tol * std::max(objective, 1e-300);
    objective = next;
  }
  std::ostringstream msg;
  msg << "IRLS (" << (per_entry ? "per-entry" : "per-snapshot") << " weights) from " << out.message << ", " << it
      << " iterations, objective " << initial << " -> " << objective;
  out.message = msg.str();
  out.converged = converged;
  out.summary["irls"] = {{"iterations", it}, {"weights", per_entry ? "entry" : "snapshot"},
                         {"initial_objective", initial}, {"final_objective", objective}, {"converged", converged}};
  return out;
}

}  // namespace koopctl::koopman::internal
