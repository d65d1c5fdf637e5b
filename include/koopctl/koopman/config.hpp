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
//                  λ is absolute, not scaled by the number of snapshots: the fit minimizes
//                  Σ_k |z_{k+1} - A z_k - B φ_k|² + λ |[A B]|²_F. stls (sequential thresholded least
//                  squares, SINDy-style sparsity) zeroes coefficients with |w| < t and refits the rest
//                  (closed form only, up to `iterations`, default 10).
//   solver         "closed_form" | "ceres"
//   closed_form    {"factorization": "ldlt" | "qr"}  ldlt: normal equations (default, memory
//                  O(regressors²)); qr: column-pivoting QR of the stacked regressors (more accurate
//                  for ill-conditioned lifts, needs a copy of the data).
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

std::string ToString(Method method);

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
  double lambda = 0;
  double threshold = 0;      ///< stls only
  int stls_iterations = 10;  ///< stls only
  SolverType solver = SolverType::kClosedForm;
  std::string factorization = "ldlt";
  LossType loss = LossType::kSquared;
  double loss_scale = 1;
  RankType rank_type = RankType::kFull;
  int rank = 0;          ///< RankType::kInteger
  double energy = 1;     ///< RankType::kEnergy
  std::uint64_t seed = 0;
  CeresOptions ceres;
  double max_memory_gib = 8;
  std::string source = "config";  ///< for messages

  /// Throws InputError naming `source`, the key and the bad value.
  void Validate() const;
  static IdentifyConfig FromJson(const nlohmann::json& json, const std::string& source);
  nlohmann::json ToJson() const;
};

}  // namespace koopctl::koopman
