#pragma once
// Internal: the fits behind Identify(). Data layout: one matrix per episode, `features[e]` of size
// (p + q) x T_e whose column k is θ at the k-th usable sample (z = ψ(x̃) in rows 0..p-1, φ below).
// Snapshot pair k of episode e is (regressors = column k, target = rows 0..p-1 of column k + 1),
// so pairs never cross episodes. Every fit returns W = [A B]^T, (p + q) x p.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "koopctl/core/types.hpp"
#include "koopctl/koopman/config.hpp"

namespace koopctl::koopman {
class Dictionary;
}  // namespace koopctl::koopman

namespace koopctl::koopman::internal {

struct Snapshots {
  std::vector<MatrixX> features;
  int p = 0;        ///< lift size (targets)
  int q = 0;        ///< input-feature size
  long pairs = 0;   ///< snapshot pairs over all episodes
  int regressors() const { return p + q; }
};

struct FitOutput {
  MatrixX W;                 ///< (p + q) x p
  bool converged = true;
  int rank = 0;              ///< effective rank of the solve (regressors for a full-rank one)
  std::string factorization; ///< the one used (auto resolved)
  double condition_regularized = 0;  ///< of ΘᵀΘ/N + λI (scaled), closed form only
  std::string message;
  nlohmann::json summary = nlohmann::json::object();
};

/// Per-regressor standard deviation over the pairs from the column sums and the Gram (rms for a
/// constant column; 1 for a zero column).
VectorX RegressorScales(const VectorX& sum, const MatrixX& gram, long pairs);

/// `lambda_sum` is λ on the summed problem Σ_k |...|² + λ_sum |W|² (λ per sample times N).
/// `scale` (empty: none) divides regressor j by scale[j] before the solve; W comes back unscaled.
/// The normal equations are all the ldlt, eig and auto solves read; qr and cod stack Θ from `s`
/// (null otherwise).
FitOutput FitClosedForm(const MatrixX& gram, const MatrixX& cross, long pairs, const IdentifyConfig& config,
                        double lambda_sum, const VectorX& scale, const Snapshots* s);
FitOutput FitCeres(const Snapshots& s, const IdentifyConfig& config, double lambda_sum);
/// Huber / Cauchy by IRLS from `start` (the closed form): see fit_irls.cpp.
FitOutput FitIrls(const Snapshots& s, const IdentifyConfig& config, double lambda_sum, FitOutput start);
FitOutput FitDmd(const Snapshots& s, const IdentifyConfig& config, double lambda_sum);

/// What the fits for control read beside the one-step fit: the normal equations (summed), λ on
/// the summed problem, the ridge's per-regressor factors d (the standardization's, else 1), the
/// states per episode (samples x n; feature column k is sample k + delay) and the output map C.
struct ControlFitInput {
  const Snapshots& s;
  const MatrixX& gram;
  const MatrixX& cross;
  const IdentifyConfig& config;
  double lambda_sum;
  VectorX d;
  const std::vector<MatrixX>& states;
  int delay;
  const MatrixX& C;
  /// The input_product terms of φ (null or empty: none); the multi-step fit feeds them back from
  /// the predicted state, as validate does.
  const Dictionary* input_lift = nullptr;
};

/// After the one-step fit `fit`: the multi-step objective and/or the stability constraint
/// (config.hpp), by L-BFGS from it. Replaces fit->W, adds "multi_step" / "stability" and
/// "one_step_residual_ratio" to fit->summary, and clears fit->converged when L-BFGS stopped
/// short. Throws InputError for a horizon longer than an episode.
void FitForControl(const ControlFitInput& in, FitOutput* fit);

/// Why the fit `config` asks for must hold all of Θ in memory (empty: it streams), and the bytes
/// it holds per lifted entry.
std::string NeedsAllOfTheta(const IdentifyConfig& config, double* bytes_per_entry);

/// Rank chosen from singular values s (descending) for an N x R matrix, per config.rank_*.
int ChooseRank(const VectorX& singular_values, long rows, long cols, const IdentifyConfig& config);

}  // namespace koopctl::koopman::internal
