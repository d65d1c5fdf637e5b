#pragma once
// Gain tuning by NLopt: minimise a scalar objective J(θ) over a box of controller parameters,
// with the simulator as the (derivative-free) evaluator. koopctl does no optimisation of its
// own; this wraps nlopt::opt and records what it did, in the shape of Ceres's Solver::Summary.
//
// Problem-file block, per controller (`"tuning": {"pid": {...}, "fosmc": {...}}`) or, for a
// problem that tunes one controller, directly (`"tuning": {"parameters": [...], ...}`):
//   "parameters": [{"key": "kp", "joint": 0|1 (optional), "lower": 1, "upper": 500,
//                   "log": true, "initial": 40 (optional)}, ...]
//   "algorithm": "LN_BOBYQA" | "LN_NELDERMEAD" | "LN_SBPLX" | "LN_COBYLA" | "GN_CRS2_LM"
//                | "GN_DIRECT_L" | "GN_ISRES"                          (default LN_BOBYQA)
//   "budget": 100        maximum number of objective evaluations (nlopt set_maxeval)
//   "xtol_rel": 1e-4     relative step tolerance, in the search space (below)
//   "seed": 0            nlopt::srand before every run: stochastic algorithms repeat exactly
//   "set": ["path=value", ...]  overrides applied for this tuning only (e.g. a finer control period)
// `key` is a dotted path inside the controller's block. A per-joint key (a 2-vector such as kp)
// tunes both joints with one value unless `joint` is given. A `log` parameter is searched in
// z = ln θ (bounds ln lower, ln upper; lower > 0), so that a gain is explored by ratios.
//
// Minimize() evaluates J at the initial point first (Summary::initial_cost; not counted in the
// budget), then runs NLopt; the best point is the lowest J seen, the initial point included.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "koopctl/core/config.hpp"

namespace koopctl::tune {

struct Parameter {
  std::string key;              ///< dotted path inside the controller block
  std::optional<int> joint;     ///< 0 or 1 for one entry of a per-joint key
  double lower = 0, upper = 0;  ///< lower < upper
  bool log = false;
  std::optional<double> initial;  ///< else the controller's current value, clamped into bounds
  /// "kp", "kp[1]": how the parameter is named in outputs and messages.
  std::string Label() const;
};

struct TuningOptions {
  std::vector<Parameter> parameters;
  std::string algorithm = "LN_BOBYQA";
  long budget = 100;
  double xtol_rel = 1e-4;
  std::uint64_t seed = 0;
  std::vector<std::string> set;
  std::string location;  ///< "file: tuning.pid", for messages

  /// Reads and finishes a tuning block; InputError names file and key (an unknown algorithm
  /// with the nearest supported name suggested, lower >= upper, log with lower <= 0).
  static TuningOptions FromConfig(ConfigNode& node);
  /// Throws InputError naming `location` and the bad value.
  void Validate() const;
  Json ToJson() const;
};

/// The supported NLopt algorithm names.
const std::vector<std::string>& SupportedAlgorithms();
/// True for the algorithms that draw random numbers (seeded by TuningOptions::seed).
bool IsStochastic(const std::string& algorithm);

struct Evaluation {
  long index = 0;               ///< 1-based NLopt evaluation count
  std::vector<double> values;   ///< θ, natural (not log) units
  double cost = 0;
};

struct TuneSummary {
  std::string status;    ///< NLopt's result code as text (nlopt_result_to_string), e.g. MAXEVAL_REACHED
  std::string message;   ///< what it means for this run
  bool usable = false;   ///< the best point is a valid result (every positive code, ROUNDOFF_LIMITED)
  long evaluations = 0;  ///< NLopt's objective calls (the initial-point evaluation not counted)
  std::vector<double> initial_values, best_values;
  double initial_cost = 0, best_cost = 0;
  std::vector<Evaluation> history;
  std::string BriefReport() const;
  Json ToJson() const;
};

using Objective = std::function<double(const std::vector<double>& values)>;

/// Minimises `objective` from `initial` (inside the bounds). An exception thrown by the objective
/// stops NLopt and is rethrown unchanged. Throws RunError if NLopt fails before any evaluation.
TuneSummary Minimize(const TuningOptions& options, const std::vector<double>& initial,
                     const Objective& objective);

}  // namespace koopctl::tune
