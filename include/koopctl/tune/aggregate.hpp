#pragma once
// How the costs J_s of a scenario set (tune/scenarios.hpp) become the one number the tuner
// minimises. Problem-file key `tuning.<controller>.aggregate`:
//   "mean"           Σ_s w_s J_s, the scenario weights w_s as given (default; not normalised, so
//                    a one-scenario problem costs exactly its J)
//   "max"            max_s J_s over the scenarios with w_s > 0: the worst case
//   {"cvar": alpha}  conditional value at risk at level alpha in (0, 1): the expected J over the
//                    worst (1 - alpha) share of the scenario probability, p_s = w_s / Σ w
//                    (Rockafellar & Uryasev, J. Risk 2 (2000), eq. for discrete distributions:
//                    sort J descending, take whole scenarios while their mass fits in 1 - alpha
//                    and the fitting fraction of the next one). alpha → 1 tends to max,
//                    alpha = 0 would be the (normalised) mean.
// The reduction runs over the scenarios in their fixed order, serially: the result does not
// depend on how many threads computed the J_s.

#include <span>
#include <string>

#include "koopctl/core/config.hpp"
#include "koopctl/core/schema.hpp"

namespace koopctl::tune {

struct Aggregate {
  enum class Kind { kMean, kMax, kCvar };
  Kind kind = Kind::kMean;
  double alpha = 0;  ///< kCvar only, in (0, 1)

  /// Reads `value` ("mean", "max" or {"cvar": alpha}); InputError names `where`.
  static Aggregate FromJson(const Json& value, const std::string& where);
  // The schema's Custom interface (core/schema.hpp): a value that is a string or an object.
  static void ReadFrom(ConfigNode& node, const std::string& key, Aggregate* value);
  static Json ToJson(const Aggregate& value);
  static Json JsonSchema();
  /// The aggregate of `costs` under `weights` (same size, weights >= 0, not all zero).
  double Combine(std::span<const double> costs, std::span<const double> weights) const;
};

}  // namespace koopctl::tune
