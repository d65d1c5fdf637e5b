#pragma once
// Identification options (the config file `IDENT.json` of `koopctl identify`).
//
// Keys (contract; unknown keys are InputErrors that suggest the nearest valid key):
//   state          [names]        state columns, in order (default: every state column of the data)
//   input          [names]        input columns, may be [] (default: every input column of the data
//                                 for dmd and edmdc, none for edmd)
//   method         "dmd" | "edmd" | "edmdc"
//                  dmd: identity lift with SVD truncation (`rank`), inputs (if any) give B;
//                  edmd: dictionary lift, no input; edmdc: dictionary lift with inputs (A and B).
//   dictionary     [specs]        lifts concatenated in order (see dictionary.hpp, dictionaries/)
//   regularization {"type": "ridge", "lambda": λ} or {"type": "stls", "lambda": λ, "threshold": t}
//                  λ is per sample: with N snapshot pairs the fit minimizes
//                  (1/N) Σ_k |z_{k+1} - A z_k - B φ_k|² + λ |[A B]|²_F, i.e. it solves
//                  (ΘᵀΘ/N + λI) W = ΘᵀY/N, so the same λ means the same at any data size (the same
//                  data repeated 4 times gives the same model). {"lambda_absolute": μ} instead
//                  minimizes Σ_k |...|² + μ |[A B]|²_F (μ = λN; the meaning before 2026-12).
//                  stls (sequential thresholded least squares, SINDy-style sparsity) zeroes
//                  coefficients with |w| < t and refits the rest (closed form only, up to
//                  `iterations`, default 10).
//   scale          "none" (default) | "standardize": regressor j (a lifted feature or input
//                  feature) is divided by its standard deviation over the pairs (its rms if
//                  constant) before the solve, so λ weighs every feature alike; the factors are
//                  stored in the model's fit and folded back into A and B, which are in the
//                  original units (prediction undoes the scaling). No centering: the model
//                  z+ = A z + B φ has no intercept to absorb it. Closed form only.
//   solver         "closed_form" | "ceres"
//   closed_form    {"factorization": "auto" | "ldlt" | "qr" | "cod"}
//                  ldlt: normal equations (memory O(regressors²)); qr: column-pivoting QR of the
//                  stacked regressors; cod: complete orthogonal decomposition of the stacked
//                  [Θ/√N; √λ I] (rank-revealing: minimum-norm least squares, the same answer as
//                  numpy.linalg.lstsq), with the rank threshold |r_ii| <= ε max(rows, cols) |r_11|
//                  (LAPACK's and numpy's default rcond); auto (default): ldlt when the condition
//                  number of ΘᵀΘ/N + λI is at most 1e6 (LDLT's error is about ε times that:
//                  1e-10), else cod. The model records the factorization and the effective rank.
//   time           {"tolerance": r, "resample": "none" | "linear"}  r (default 2e-3): a step may
//                  differ from the mean step by r times it, so that a log printed with few digits
//                  is not taken for a jittered one (a 128 Hz log up to 1 s printed with 5
//                  significant digits has steps off by up to 1.3e-3); the mean step is the model's
//                  dt. resample "linear"
//                  puts jittered logs on a uniform grid of the mean step (states interpolated
//                  linearly, inputs held between samples and averaged over each grid step); without
//                  it a step outside the
//                  tolerance is refused.
//   loss           {"type": "squared" | "huber" | "cauchy", "scale": s}   Ceres only
//   rank           dmd only: an integer r, an energy fraction in (0, 1), or "optimal"
//                  (Gavish–Donoho hard threshold for unknown noise, ω(β) · median singular value)
//   seed           unsigned integer for anything random (k-means), default 0
//   ceres          {"max_iterations", "linear_solver": "dense_qr" | "dense_normal_cholesky" |
//                   "sparse_normal_cholesky", "num_threads", "function_tolerance"}
//   max_memory_gib refuse a data set whose regressor matrix would need more (default 8)

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace koopctl::koopman {

enum class Method { kDmd, kEdmd, kEdmdc };
enum class SolverType { kClosedForm, kCeres };
enum class RegularizationType { kRidge, kStls };
enum class LossType { kSquared, kHuber, kCauchy };
enum class RankType { kFull, kInteger, kEnergy, kOptimal };
enum class Factorization { kAuto, kLdlt, kQr, kCod };
enum class Scaling { kNone, kStandardize };
enum class Resample { kNone, kLinear };

std::string ToString(Method method);
std::string ToString(Factorization factorization);
std::string ToString(Resample resample);

/// How timestamps are checked and, by choice, resampled (the config's `time` block).
struct TimeOptions {
  double tolerance = 2e-3;  ///< relative deviation of a step from the mean step
  Resample resample = Resample::kNone;
  nlohmann::json ToJson() const;
};

struct CeresOptions {
  int max_iterations = 100;
  std::string linear_solver = "dense_normal_cholesky";
  int num_threads = 1;
  /// Relative cost change that ends a row's solve. 1e-12 is near the rounding floor of a sum of
  /// 1e5 squared residuals: tighter values make Levenberg–Marquardt reject round-off-sized steps
  /// at the optimum ("consecutive invalid steps") instead of stopping.
  double function_tolerance = 1e-12;
};

struct IdentifyConfig {
  std::optional<std::vector<std::string>> state, input;
  Method method = Method::kEdmdc;
  nlohmann::json dictionary = nlohmann::json::array({{{"type", "identity"}}});
  RegularizationType regularization = RegularizationType::kRidge;
  double lambda = 0;                    ///< per sample (see the header)
  std::optional<double> lambda_absolute;  ///< on the summed problem; replaces lambda when set
  double threshold = 0;      ///< stls only
  int stls_iterations = 10;  ///< stls only
  SolverType solver = SolverType::kClosedForm;
  Factorization factorization = Factorization::kAuto;
  Scaling scale = Scaling::kNone;
  TimeOptions time;
  LossType loss = LossType::kSquared;
  double loss_scale = 1;
  RankType rank_type = RankType::kFull;
  int rank = 0;          ///< RankType::kInteger
  double energy = 1;     ///< RankType::kEnergy
  std::uint64_t seed = 0;
  CeresOptions ceres;
  double max_memory_gib = 8;
  std::string source = "config";  ///< for messages

  /// λ on the summed problem Σ_k |...|² + λ_abs |W|² for N snapshot pairs.
  double AbsoluteLambda(long pairs) const { return lambda_absolute ? *lambda_absolute : lambda * static_cast<double>(pairs); }
  /// Throws InputError naming `source`, the key and the bad value.
  void Validate() const;
  static IdentifyConfig FromJson(const nlohmann::json& json, const std::string& source);
  nlohmann::json ToJson() const;
};

}  // namespace koopctl::koopman
