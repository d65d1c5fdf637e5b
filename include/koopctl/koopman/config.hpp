#pragma once
// Identification options (the config file `IDENT.json` of `koopctl identify`), declared once
// below (core/schema.hpp): every key with its default, range or choices and a one-line doc; the
// reader, `koopctl schema identify` and the written-back config (a model's fit.config) all come
// from these declarations. What the one-line docs cannot say:
//
//   regularization.lambda is per sample: with N snapshot pairs the fit minimizes
//     (1/N) Σ_k |z_{k+1} - A z_k - B φ_k|² + λ |[A B]|²_F, i.e. it solves (ΘᵀΘ/N + λI) W = ΘᵀY/N,
//     so the same λ means the same at any data size (the same data repeated 4 times gives the
//     same model). lambda_absolute μ instead minimizes Σ_k |...|² + μ |[A B]|²_F (μ = λN; the
//     meaning before 2026-12). stls (sequential thresholded least squares, SINDy-style sparsity)
//     zeroes coefficients with |w| < threshold and refits the rest (closed form only).
//   scale "standardize" divides regressor j by its standard deviation over the pairs (its rms if
//     constant) before the solve, so that λ weighs every feature alike; the factors are stored in
//     the model's fit and folded back into A and B, which stay in the original units. No
//     centering: z+ = A z + B φ has no intercept to absorb it.
//   closed_form.factorization: ldlt solves the normal equations ΘᵀΘ/N + λI (memory O(regressors²)),
//     with a residual check (normwise backward error in the fit's solver_summary; one step of
//     iterative refinement above 1e-14); eig is the symmetric eigendecomposition of the same
//     p x p matrix, rank-revealing: eigenvalues at or below regressors · ε · λ_max (the rounding
//     level of a computed Gram) are dropped, the minimum-norm answer. Both read only the normal
//     equations, which identify accumulates from Θ in fixed-size chunks without holding it
//     (lifted_pairs.hpp). qr is a column-pivoting QR of the stacked regressors; cod a complete
//     orthogonal decomposition of [Θ/√N; √λ I] (minimum-norm least squares, numpy.linalg.lstsq's
//     answer, with LAPACK's rank threshold |r_ii| <= ε max(rows, cols) |r_11|): both hold all of
//     Θ (about 3 copies), refused against max_memory_gib and the memory budget. auto: ldlt, by
//     the accuracy it buys (backward stable; with λ > 0 it predicts as the cod does, to 1e-8 in
//     held-out nrmse on the paper's data at cond 1e16, though coefficients in directions Θ does
//     not resolve differ), unless the Gram is numerically singular and λ = 0 (then eig, the
//     minimum-norm answer) or LDLT's residual stays above 1e-10 (then eig); cod only when asked.
//   time.tolerance (default 2e-3): each stamp may lie off the uniform grid that fits the stamps
//     best (t0 + k dt, least squares) by half its printed resolution (inferred from the digits
//     its file prints, io/trajectory.hpp: %.5g rounds to 0.01 s from 100 s on) plus this
//     fraction of dt. resample "linear" puts jittered logs on a uniform grid of the mean step
//     (states interpolated linearly, inputs held and averaged over each grid step); without it a
//     stamp outside that allowance is refused.
//   rank (dmd only): an integer r, an energy fraction in (0, 1), or "optimal" (Gavish–Donoho hard
//     threshold for unknown noise, ω(β) · median singular value).
//   objective "multi_step" (fit_multi_step.hpp) minimizes, over windows k (every `stride`-th
//     start) and h = 1..H (`horizon`), the weighted mean of |x_{k+h} - C ẑ_{k+h}|², ẑ_k = ψ(x̃_k)
//     (validate's lifted start), ẑ_{k+h} = A ẑ_{k+h-1} + B φ_{k+h-1}, plus λ |[A B]|² (scaled as
//     the one-step fit scales it), by L-BFGS in Ceres from the closed-form one-step fit. φ is the
//     recorded input features (for input_product lifts, φ(x_{k+h-1}, u) of the measured state:
//     validate re-evaluates it from C ẑ, so only the plain-input case matches validate exactly).
//     `weighting` of the (h, state i) term: uniform 1/var_i (every horizon alike, states as
//     nrmse²); one_step_normalized (default) 1/MSE_{h,i} of the one-step model at that horizon
//     (each horizon counts as much as it can improve); balanced 1/sqrt(var_i MSE_{h,i}), between.
//   stability.max_spectral_radius ρ makes ρ(A) <= ρ hold by construction: method "parametrized"
//     (default) fits A = S K S⁻¹, K = ρ M (I + MᵀM)^(-1/2) (so |K|₂ < ρ, and ρ(A) <= |K|₂), from
//     the closed form projected into the set; "project" stops at that projection (eigenvalues
//     of A clipped to ρ, B refitted in closed form). ρ <= 1 is the right prior only for a stable
//     plant: the paper's arm, linearized at upright, is open-loop unstable, and its constrained
//     fits lose accuracy at short horizons.
//   loss huber/cauchy (solver ceres) is solved by iteratively reweighted least squares from the
//     closed form: weights "snapshot" (default; one weight per pair from |r_k|, the loss of the
//     whole residual vector: outlier snapshots) or "entry" (one per pair and row: outliers in
//     single entries); method "levenberg_marquardt" keeps the per-row Ceres solve instead.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <span>
#include <vector>

#include "koopctl/core/schema.hpp"
#include "koopctl/koopman/dictionary_spec.hpp"

namespace koopctl::koopman {

enum class Method { kDmd, kEdmd, kEdmdc };
enum class SolverType { kClosedForm, kCeres };
enum class RegularizationType { kRidge, kStls };
enum class LossType { kSquared, kHuber, kCauchy };
enum class Factorization { kAuto, kLdlt, kEig, kQr, kCod };
enum class Scaling { kNone, kStandardize };
enum class Resample { kNone, kLinear };
enum class Objective { kOneStep, kMultiStep };
enum class HorizonWeighting { kUniform, kBalanced, kOneStepNormalized };
enum class StabilityMethod { kParametrized, kProject };
enum class RobustWeights { kSnapshot, kEntry };
enum class RobustMethod { kIrls, kLevenbergMarquardt };

// One name table per enum: the reader, the writer and the schema all use it.
inline std::span<const schema::Choice<Method>> Choices(Method) {
  static constexpr schema::Choice<Method> kNames[] = {
      {Method::kDmd, "dmd"}, {Method::kEdmd, "edmd"}, {Method::kEdmdc, "edmdc"}};
  return kNames;
}
inline std::span<const schema::Choice<SolverType>> Choices(SolverType) {
  static constexpr schema::Choice<SolverType> kNames[] = {{SolverType::kClosedForm, "closed_form"},
                                                          {SolverType::kCeres, "ceres"}};
  return kNames;
}
inline std::span<const schema::Choice<RegularizationType>> Choices(RegularizationType) {
  static constexpr schema::Choice<RegularizationType> kNames[] = {{RegularizationType::kRidge, "ridge"},
                                                                  {RegularizationType::kStls, "stls"}};
  return kNames;
}
inline std::span<const schema::Choice<LossType>> Choices(LossType) {
  static constexpr schema::Choice<LossType> kNames[] = {
      {LossType::kSquared, "squared"}, {LossType::kHuber, "huber"}, {LossType::kCauchy, "cauchy"}};
  return kNames;
}
inline std::span<const schema::Choice<Factorization>> Choices(Factorization) {
  static constexpr schema::Choice<Factorization> kNames[] = {{Factorization::kAuto, "auto"},
                                                             {Factorization::kLdlt, "ldlt"},
                                                             {Factorization::kEig, "eig"},
                                                             {Factorization::kQr, "qr"},
                                                             {Factorization::kCod, "cod"}};
  return kNames;
}
inline std::span<const schema::Choice<Scaling>> Choices(Scaling) {
  static constexpr schema::Choice<Scaling> kNames[] = {{Scaling::kNone, "none"}, {Scaling::kStandardize, "standardize"}};
  return kNames;
}
inline std::span<const schema::Choice<Resample>> Choices(Resample) {
  static constexpr schema::Choice<Resample> kNames[] = {{Resample::kNone, "none"}, {Resample::kLinear, "linear"}};
  return kNames;
}

inline std::span<const schema::Choice<Objective>> Choices(Objective) {
  static constexpr schema::Choice<Objective> kNames[] = {{Objective::kOneStep, "one_step"},
                                                         {Objective::kMultiStep, "multi_step"}};
  return kNames;
}
inline std::span<const schema::Choice<HorizonWeighting>> Choices(HorizonWeighting) {
  static constexpr schema::Choice<HorizonWeighting> kNames[] = {
      {HorizonWeighting::kUniform, "uniform"},
      {HorizonWeighting::kBalanced, "balanced"},
      {HorizonWeighting::kOneStepNormalized, "one_step_normalized"}};
  return kNames;
}
inline std::span<const schema::Choice<StabilityMethod>> Choices(StabilityMethod) {
  static constexpr schema::Choice<StabilityMethod> kNames[] = {{StabilityMethod::kParametrized, "parametrized"},
                                                               {StabilityMethod::kProject, "project"}};
  return kNames;
}
inline std::span<const schema::Choice<RobustWeights>> Choices(RobustWeights) {
  static constexpr schema::Choice<RobustWeights> kNames[] = {{RobustWeights::kSnapshot, "snapshot"},
                                                             {RobustWeights::kEntry, "entry"}};
  return kNames;
}
inline std::span<const schema::Choice<RobustMethod>> Choices(RobustMethod) {
  static constexpr schema::Choice<RobustMethod> kNames[] = {{RobustMethod::kIrls, "irls"},
                                                            {RobustMethod::kLevenbergMarquardt, "levenberg_marquardt"}};
  return kNames;
}

template <schema::NamedEnum E>
std::string ToString(E value) {
  return schema::ToName(value);
}

struct Regularization {
  RegularizationType type = RegularizationType::kRidge;
  double lambda = 0;                      ///< per sample (see the header)
  std::optional<double> lambda_absolute;  ///< on the summed problem; replaces lambda when set
  std::optional<double> threshold;        ///< stls only
  int iterations = 10;                    ///< stls only
  template <class Archive>
  void Serialize(Archive* a) {
    using schema::Nvp;
    a->Visit(Nvp("type", &type, "ridge (Tikhonov) or stls (sparse: thresholded refits)"));
    a->Visit(Nvp("lambda", &lambda, "λ per snapshot pair").In(Range::NonNegative()));
    a->Visit(Nvp("lambda_absolute", &lambda_absolute, "λ on the summed problem (= λ N), instead of lambda")
                 .In(Range::NonNegative()));
    a->Visit(Nvp("threshold", &threshold, "stls: coefficients below this are zeroed").In(Range::NonNegative()));
    a->Visit(Nvp("iterations", &iterations, "stls: threshold-and-refit rounds").In(Range::Closed(1, 1000)));
  }
  void Validate(const std::string& where) const;
};

struct ClosedFormOptions {
  Factorization factorization = Factorization::kAuto;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("factorization", &factorization, "auto: ldlt, eig when singular and unregularized (see config.hpp)"));
  }
};

/// How timestamps are checked and, by choice, resampled (the config's `time` block).
struct TimeOptions {
  double tolerance = 2e-3;  ///< deviation of a stamp from the fitted grid beyond its rounding, in dt
  Resample resample = Resample::kNone;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("tolerance", &tolerance, "allowed deviation of a stamp from the fitted uniform grid beyond "
                                                  "its printed resolution, as a fraction of dt")
                 .In(Range{0, 0.5, false, true}));
    a->Visit(schema::Nvp("resample", &resample, "linear: put jittered logs on a uniform grid of the mean step"));
  }
  nlohmann::json ToJson() const;
};

/// A model's fit.time: the TimeOptions its data was read with, and what reading measured. io
/// writes it; the model loader reads it back, so that validation data is read with the same
/// checks. Open: the record is diagnostics, and a newer koopctl may measure more. The measured
/// keys are absent in models whose fit recorded none (results/paper: "time": {}).
struct TimeRecord {
  static constexpr bool kOpen = true;
  TimeOptions options;
  std::optional<double> mean_step, max_relative_deviation;
  std::optional<long> samples_read, samples_resampled;  ///< with resample only
  template <class Archive>
  void Serialize(Archive* a) {
    using schema::Nvp;
    options.Serialize(a);
    a->Visit(Nvp("mean_step", &mean_step, "measured: the mean step of the data, its dt [s]").In(Range::Positive()));
    a->Visit(Nvp("max_relative_deviation", &max_relative_deviation, "measured: the largest deviation of a stamp "
                                                                    "from the fitted uniform grid, in dt")
                 .In(Range::NonNegative()));
    a->Visit(Nvp("samples_read", &samples_read, "measured (resample): samples in the files").In(Range::NonNegative()));
    a->Visit(Nvp("samples_resampled", &samples_resampled, "measured (resample): samples on the uniform grid")
                 .In(Range::NonNegative()));
  }
  nlohmann::json ToJson() const;
};

struct LossOptions {
  LossType type = LossType::kSquared;
  double scale = 1;
  std::optional<RobustWeights> weights;  ///< absent: snapshot
  std::optional<RobustMethod> method;    ///< absent: irls
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("type", &type, "robust losses need solver ceres"));
    a->Visit(schema::Nvp("scale", &scale, "residual size where the robust loss bends").In(Range::Positive()));
    a->Visit(schema::Nvp("weights", &weights, "robust: one weight per snapshot (absent) or per entry"));
    a->Visit(schema::Nvp("method", &method, "robust: irls from the closed form (absent) or levenberg_marquardt per row"));
  }
};

/// `stability`: ρ(A) <= max_spectral_radius by construction (see the header).
struct StabilityOptions {
  double max_spectral_radius = 1;
  StabilityMethod method = StabilityMethod::kParametrized;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("max_spectral_radius", &max_spectral_radius, "ρ: the bound on the spectral radius of A")
                 .In(Range::Positive())
                 .Required());
    a->Visit(schema::Nvp("method", &method, "parametrized (fitted in Ceres) or project (clip eigenvalues, refit B)"));
  }
};

/// `lbfgs`: Ceres' GradientProblemSolver for the multi-step and the stability-constrained fits.
struct LbfgsOptions {
  int max_iterations = 200;
  double function_tolerance = 1e-10;
  double gradient_tolerance = 1e-10;
  int max_lbfgs_rank = 20;
  template <class Archive>
  void Serialize(Archive* a) {
    using schema::Nvp;
    a->Visit(Nvp("max_iterations", &max_iterations, "L-BFGS iterations").In(Range{1, Range{}.hi, false, false}));
    a->Visit(Nvp("function_tolerance", &function_tolerance, "relative objective change that ends the fit")
                 .In(Range::Open(0, 1)));
    a->Visit(Nvp("gradient_tolerance", &gradient_tolerance, "max-norm of the gradient that ends the fit (the "
                                                            "objective is a normalized mean)")
                 .In(Range::Open(0, 1)));
    a->Visit(Nvp("max_lbfgs_rank", &max_lbfgs_rank, "pairs kept by the Hessian approximation")
                 .In(Range::Closed(1, 1000)));
  }
};

/// `rank` (dmd): absent (full), an integer r >= 1, an energy fraction in (0, 1), or "optimal".
struct RankSpec {
  enum class Type { kFull, kInteger, kEnergy, kOptimal };
  Type type = Type::kFull;
  int rank = 0;       ///< Type::kInteger
  double energy = 1;  ///< Type::kEnergy
  static void ReadFrom(ConfigNode& node, const std::string& key, RankSpec* value);
  static Json ToJson(const RankSpec& value);
  static Json JsonSchema();
};
using RankType = RankSpec::Type;

struct CeresOptions {
  int max_iterations = 100;
  std::string linear_solver = "dense_normal_cholesky";
  int num_threads = 1;
  /// Relative cost change that ends a row's solve. 1e-12 is near the rounding floor of a sum of
  /// 1e5 squared residuals: tighter values make Levenberg–Marquardt reject round-off-sized steps
  /// at the optimum ("consecutive invalid steps") instead of stopping.
  double function_tolerance = 1e-12;
  template <class Archive>
  void Serialize(Archive* a) {
    using schema::Nvp;
    a->Visit(Nvp("max_iterations", &max_iterations, "Levenberg–Marquardt iterations per row")
                 .In(Range::Closed(1, 1e6)));
    a->Visit(Nvp("linear_solver", &linear_solver, "Ceres' linear solver")
                 .OneOf({"dense_qr", "dense_normal_cholesky", "sparse_normal_cholesky"}));
    a->Visit(Nvp("num_threads", &num_threads, "threads per row's solve").In(Range::Closed(1, 1024)));
    a->Visit(Nvp("function_tolerance", &function_tolerance, "relative cost change that ends a row's solve")
                 .In(Range::Open(0, 1)));
  }
};

struct IdentifyConfig {
  std::optional<std::string> schema_uri;  ///< written back only when given
  std::optional<std::vector<std::string>> state, input;
  Method method = Method::kEdmdc;
  DictionaryList dictionary{{DictionarySpec{IdentitySpec{}}}};
  Regularization regularization;
  SolverType solver = SolverType::kClosedForm;
  ClosedFormOptions closed_form;
  Scaling scale = Scaling::kNone;
  TimeOptions time;
  LossOptions loss;
  RankSpec rank;
  std::uint64_t seed = 0;
  CeresOptions ceres;
  double max_memory_gib = 8;
  std::optional<Objective> objective;          ///< absent: one_step
  std::optional<int> horizon;                  ///< multi_step; absent: 50
  std::optional<HorizonWeighting> weighting;   ///< multi_step; absent: one_step_normalized
  std::optional<int> stride;                   ///< multi_step; absent: 1
  std::optional<StabilityOptions> stability;   ///< absent: unconstrained
  std::optional<LbfgsOptions> lbfgs;           ///< absent: the defaults
  std::string source = "config";  ///< for messages (not a key)

  template <class Archive>
  void Serialize(Archive* a) {
    using schema::Nvp;
    a->Visit(Nvp("$schema", &schema_uri, "the JSON Schema of this file, for editors (ignored by koopctl)"));
    a->Visit(Nvp("state", &state, "state columns, in order; absent: q1, q2, dq1, dq2"));
    a->Visit(Nvp("input", &input, "input columns, may be []; absent: tau1, tau2 (none for edmd)"));
    a->Visit(Nvp("method", &method, "dmd: identity lift, SVD rank; edmd: dictionary, no input; edmdc: with inputs"));
    a->Visit(Nvp("dictionary", &dictionary, "lifts concatenated in order"));
    a->Visit(Nvp("regularization", &regularization, "the penalty on [A B]"));
    a->Visit(Nvp("solver", &solver, "closed_form (exact least squares) or ceres (robust losses)"));
    a->Visit(Nvp("closed_form", &closed_form, "options of the closed-form solver"));
    a->Visit(Nvp("scale", &scale, "standardize: divide each regressor by its std before the solve"));
    a->Visit(Nvp("time", &time, "timestamp checks and resampling"));
    a->Visit(Nvp("loss", &loss, "ceres: the loss of each residual"));
    a->Visit(Nvp("rank", &rank, "dmd: an integer, an energy fraction in (0, 1) or \"optimal\"; absent: full"));
    // Doubles carry integers exactly to 2^53; a larger seed would be rounded.
    a->Visit(Nvp("seed", &seed, "seeds everything random (k-means)").In(Range::Seed()));
    a->Visit(Nvp("ceres", &ceres, "options of the ceres solver"));
    a->Visit(Nvp("max_memory_gib", &max_memory_gib, "refuse data whose regressor matrix needs more").In(Range::Positive()));
    a->Visit(Nvp("objective", &objective, "one_step (absent) or multi_step: the error over a horizon of rollouts"));
    a->Visit(Nvp("horizon", &horizon, "multi_step: steps H of each rollout window (absent: 50)")
                 .In(Range::Closed(1, 1e6)));
    a->Visit(Nvp("weighting", &weighting, "multi_step: weight of each (horizon, state) term (absent: "
                                          "one_step_normalized)"));
    a->Visit(Nvp("stride", &stride, "multi_step: samples between window starts (absent: 1)").In(Range::Closed(1, 1e6)));
    a->Visit(Nvp("stability", &stability, "ρ(A) <= max_spectral_radius by construction; absent: unconstrained"));
    a->Visit(Nvp("lbfgs", &lbfgs, "options of the L-BFGS fits (multi_step, stability)"));
  }

  bool multi_step() const { return objective.value_or(Objective::kOneStep) == Objective::kMultiStep; }
  int horizon_steps() const { return horizon.value_or(50); }
  int window_stride() const { return stride.value_or(1); }
  HorizonWeighting horizon_weighting() const { return weighting.value_or(HorizonWeighting::kOneStepNormalized); }
  LbfgsOptions lbfgs_options() const { return lbfgs.value_or(LbfgsOptions{}); }

  /// λ on the summed problem Σ_k |...|² + λ_abs |W|² for N snapshot pairs.
  double AbsoluteLambda(long pairs) const {
    return regularization.lambda_absolute ? *regularization.lambda_absolute
                                          : regularization.lambda * static_cast<double>(pairs);
  }
  /// The checks across keys; throws InputError naming `source`, the key and the bad value.
  void Validate() const;
  static IdentifyConfig FromJson(const Json& json, const std::string& source);
  Json ToJson() const { return schema::Write(*this); }
};

}  // namespace koopctl::koopman
