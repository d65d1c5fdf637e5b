#pragma once
// Koopman identification from trajectory data: DMD, EDMD and EDMDc, closed form or Ceres.
//
// With regressors θ_k = [z_k; φ_k] (z_k = ψ(x̃_k), φ_k = [u_k, ψ_u(x_k) ⊗ u_k]) and targets z_{k+1},
// for every snapshot pair inside an episode (from index delay() on), the fit is
//
//   [A B] = argmin (1/N) Σ_k ρ(|z_{k+1} - [A B] θ_k|²) + λ |[A B]|²_F
//
// solved row by row (rows are independent problems sharing θ); λ is per sample (config.hpp), so
// the objective is divided by the number of pairs N. ρ is the identity for the closed
// form and the squared loss, Huber or Cauchy otherwise. DMD instead solves the unregularized
// problem with the pseudo-inverse of the SVD of Θ truncated to the chosen rank (λ, if given,
// becomes the Tikhonov filter s / (s² + Nλ)).
//
// Throws InputError for a bad config or data (naming source and key): too few snapshot pairs for
// the regressors (counts given), a regressor matrix above max_memory_gib (estimate given), a config
// that does not fit the data. Throws RunError if Ceres fails.

#include <nlohmann/json.hpp>

#include <string>

#include "koopctl/koopman/config.hpp"
#include "koopctl/koopman/model.hpp"
#include "koopctl/koopman/trajectories.hpp"

namespace koopctl::koopman {

enum class IdentifyStatus { kConverged, kNoConvergence };

struct IdentifyResult {
  explicit IdentifyResult(KoopmanModel fitted) : model(std::move(fitted)) {}
  KoopmanModel model;
  IdentifyStatus status = IdentifyStatus::kConverged;
  std::string message;   ///< one line, as Ceres's Summary::BriefReport()
  long snapshots = 0;    ///< snapshot pairs used
  int regressors = 0;    ///< p + q
  double residual_rms = 0;       ///< sqrt(mean over pairs of |z_{k+1} - [A B] θ_k|²)
  double condition_number = 0;   ///< of Θ (sqrt of that of Θ^T Θ)
  int rank = 0;                  ///< numerical rank of Θ, or the DMD truncation rank
  int effective_rank = 0;        ///< rank the solve used (COD/QR rank, DMD truncation; regressors for LDLT)
  double condition_regularized = 0;  ///< of ΘᵀΘ/N + λI as solved (closed form; 0 otherwise)
  double lambda = 0;             ///< per sample, as applied
  VectorX residual_rms_per_state;    ///< sqrt(mean over pairs of (C (z_{k+1} - [A B] θ_k))_i²)
  double seconds = 0;            ///< wall time of Identify
  nlohmann::json timing;         ///< wall time per phase (lift, normal equations, solve, ...)

  /// One line: method, pairs, regressors, residual, condition number, rank, solver message.
  std::string BriefReport() const;
  /// A few lines for a terminal: sizes, rank and conditioning, λ, the solve, residual per state,
  /// time per phase (what `koopctl identify` prints on stderr).
  std::string Summary() const;
};

/// With `distributed` (`koopctl identify` under mpirun), a collective over the MPI ranks
/// (core/dist.hpp): every rank passes the same data and config, the streamed sums over the
/// snapshot pairs are split across the ranks in the fixed chunk tree (the same bits as one
/// process), every rank returns the same result, and a failure on any rank throws dist::Failure
/// on every rank. Fits that hold all of Θ run whole on every rank.
IdentifyResult Identify(const Trajectories& data, const IdentifyConfig& config, bool distributed = false);

}  // namespace koopctl::koopman
