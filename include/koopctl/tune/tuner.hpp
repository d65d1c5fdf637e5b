#pragma once
// Gain tuning by NLopt: minimise a scalar objective J(θ) over a box of controller parameters,
// subject to inequality constraints g_i(θ) <= 0, with the simulator as the (derivative-free)
// evaluator. koopctl does no optimisation of its own; this wraps nlopt::opt and records what it
// did, in the shape of Ceres's Solver::Summary.
//
// Problem-file block, per controller (`"tuning": {"pid": {...}, "fosmc": {...}}`) or, for a
// problem that tunes one controller, directly (`"tuning": {"parameters": [...], ...}`):
//   "parameters": [{"key": "kp", "joint": 0..N-1 (optional), "lower": 1, "upper": 500,
//                   "log": true, "initial": 40 (optional)}, ...]
//   "algorithm": "LN_BOBYQA" (default) | one of SupportedAlgorithms() | "AUGLAG:<name>"
//                or a chain ["GN_DIRECT_L", "LN_BOBYQA"]: each stage starts from the best point
//                so far and gets its share of the budget
//   "budget_split": [0.3, 0.7]  the stages' shares of the budget (default: equal)
//   "starts": 1          local (LN_) stages run this many searches, from the incumbent and from
//                        starts - 1 points drawn uniformly in the box (search space) with
//                        Rng(SubSeed(seed, ...)), sharing the stage's budget; the best is kept
//   "budget": 100        maximum number of evaluations over all stages and starts
//   "xtol_rel": 1e-4     relative step tolerance, in the search space (below)
//   "seed": 0            seeds every random draw: NLopt's (nlopt::srand with SubSeed(seed, search)
//                        before each search; NLopt's generator is thread-local) and the starts
//   "constraints": [...] tune/constraints.hpp; needs LN_COBYLA, GN_ISRES or AUGLAG in every stage
//   "aggregate": "mean"  tune/aggregate.hpp (used by the evaluator, not here)
//   "set": ["path=value", ...]  overrides applied for this tuning only (e.g. a torque limit)
// `key` is a dotted path inside the controller's block. A per-joint key (a 2-vector such as kp)
// tunes every joint with one value unless `joint` is given. A `log` parameter is searched in
// z = ln θ (bounds ln lower, ln upper; lower > 0), so that a gain is explored by ratios.
// "AUGLAG:<name>" is NLopt's augmented Lagrangian around <name>: the constraints move into a
// sequence of bound-constrained subproblems that <name> solves (NLopt's AUGLAG, not a penalty of
// ours).
//
// Minimize() evaluates the initial point first (Summary::initial; not counted in the budget),
// then runs the stages. The best point is the best seen, the initial point included: a feasible
// point (every g_i <= 0) beats an infeasible one; among feasible points the lower J wins, among
// infeasible ones the smaller total violation Σ max(g_i, 0). Ties keep the earlier point.
// Searches of one stage may run in parallel (oneTBB); each keeps its own history, and the
// histories are joined in search order, so the result does not depend on the thread count.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "koopctl/core/config.hpp"
#include "koopctl/core/schema.hpp"
#include "koopctl/tune/aggregate.hpp"
#include "koopctl/tune/constraints.hpp"

namespace koopctl::tune {

struct Parameter {
  std::string key;              ///< dotted path inside the controller block
  std::optional<int> joint;     ///< 0 or 1 for one entry of a per-joint key
  double lower = 0, upper = 0;  ///< lower < upper
  bool log = false;
  std::optional<double> initial;  ///< else the controller's current value, clamped into bounds
  template <class Archive>
  void Serialize(Archive* a) {
    using schema::Nvp;
    a->Visit(Nvp("key", &key, "dotted key inside the controller block (kp, alpha, fractional.tolerance)").Required());
    a->Visit(Nvp("joint", &joint, "a joint (0-based): one entry of a per-joint key; absent: every joint with one value")
                 .In(Range::Closed(0, kMaxJoints - 1)));
    a->Visit(Nvp("lower", &lower, "lower bound").Required());
    a->Visit(Nvp("upper", &upper, "upper bound, > lower").Required());
    a->Visit(Nvp("log", &log, "search in z = ln θ (by ratios); needs lower > 0"));
    a->Visit(Nvp("initial", &initial, "start value in [lower, upper]; absent: the controller's, clamped"));
  }
  /// The checks across fields (lower < upper, log needs lower > 0, initial in the bounds, a key
  /// path); InputError names `where`.key and the bad value.
  void Validate(const std::string& where) const;
  /// "kp", "kp[1]": how the parameter is named in outputs and messages.
  std::string Label() const;
};

/// The algorithm chain, one NLopt name per stage: a name or a non-empty list of names in the file.
struct AlgorithmChain : std::vector<std::string> {
  using std::vector<std::string>::vector;
  AlgorithmChain() = default;
  AlgorithmChain(std::vector<std::string> names) : std::vector<std::string>(std::move(names)) {}  // NOLINT: a chain is its names
  // The schema's Custom interface (core/schema.hpp). Reading names the bad entry and suggests
  // the nearest supported name; one stage is written back as a string.
  static void ReadFrom(ConfigNode& node, const std::string& key, AlgorithmChain* value);
  static Json ToJson(const AlgorithmChain& value);
  static Json JsonSchema();
};

struct TuningOptions {
  std::vector<Parameter> parameters;
  AlgorithmChain algorithms{"LN_BOBYQA"};
  std::vector<double> budget_split;  ///< empty: equal shares
  long starts = 1;
  long budget = 100;
  double xtol_rel = 1e-4;
  std::uint64_t seed = 0;
  std::vector<Constraint> constraints;  ///< expanded (tune/constraints.hpp)
  Aggregate aggregate;
  std::vector<std::string> set;
  std::string location;  ///< "file: tuning.pid", for messages

  template <class Archive>
  void Serialize(Archive* a) {
    using schema::Nvp;
    a->Visit(Nvp("parameters", &parameters, "the tuned parameters (non-empty; keys must not overlap)").Required());
    a->Visit(Nvp("algorithm", &algorithms,
                 "NLopt algorithm, \"AUGLAG:<name>\", or a chain, one per stage, each starting from the best point so far"));
    a->Visit(Nvp("budget", &budget, "maximum number of evaluations over all stages and starts").In(Range::Closed(1, 1e7)));
    a->Visit(Nvp("budget_split", &budget_split, "the stages' shares of the budget, summing to 1; empty: equal")
                 .In(Range::Positive()));
    a->Visit(Nvp("starts", &starts, "searches per local (LN_) stage: the incumbent and starts - 1 seeded draws in the box")
                 .In(Range::Closed(1, 1e4)));
    a->Visit(Nvp("xtol_rel", &xtol_rel, "relative step tolerance, in the search space").In(Range::NonNegative()));
    a->Visit(Nvp("seed", &seed, "seeds NLopt's draws and the starts").In(Range::Seed()));
    a->Visit(Nvp("constraints", &constraints, "g_i(θ) <= 0 over every scenario; needs LN_COBYLA, GN_ISRES or AUGLAG"));
    a->Visit(Nvp("aggregate", &aggregate, "how the scenario costs combine: \"mean\", \"max\" or {\"cvar\": alpha}"));
    a->Visit(Nvp("set", &set, "\"path=value\" overrides applied for this tuning only (e.g. a torque limit)"));
  }

  /// Reads and finishes a tuning block; InputError names file and key (an unknown algorithm
  /// with the nearest supported name suggested, lower >= upper, log with lower <= 0, a
  /// constraint given to a stage that cannot take one).
  static TuningOptions FromConfig(ConfigNode& node);
  /// Throws InputError naming `location` and the bad value.
  void Validate() const;
  /// Evaluations per stage: the budget split by budget_split (each stage >= 1).
  std::vector<long> StageBudgets() const;
  /// As tune.json records the settings: the declared keys but the parameters and constraints
  /// (recorded apart), with stage_budgets and stochastic.
  Json ToJson() const;
};

/// The schema of the `tuning` key of a problem file: one block (with `parameters`), or blocks by
/// controller name.
Json TuningSchema();

/// The supported NLopt algorithm names (without the AUGLAG: prefix).
const std::vector<std::string>& SupportedAlgorithms();
/// True for the algorithms that draw random numbers (seeded by TuningOptions::seed).
bool IsStochastic(const std::string& algorithm);
/// True if NLopt's `algorithm` takes inequality constraints itself (or it is AUGLAG:...).
bool TakesConstraints(const std::string& algorithm);

/// What the objective returns at one point.
struct Point {
  double cost = 0;
  std::vector<double> g;  ///< constraint values, one per constraint, feasible when all <= 0
  bool Feasible() const;
  double Violation() const;  ///< Σ max(g_i, 0)
};

struct Evaluation {
  long index = 0;               ///< 1-based, in the joined history
  std::vector<double> values;   ///< θ, natural (not log) units
  double cost = 0;
  std::vector<double> g;
  int stage = 0, start = 0;
};

struct StageSummary {
  std::string algorithm;
  long budget = 0, evaluations = 0;
  long starts = 1;
  std::vector<std::string> status;  ///< NLopt's result per start
  Json ToJson() const;
};

struct TuneSummary {
  std::string status;    ///< NLopt's result code as text for the last stage, or INFEASIBLE
  std::string nlopt_status;  ///< NLopt's result code of the last stage's first start
  std::string message;   ///< what it means for this run
  bool usable = false;   ///< the best point is a valid result (every positive code, ROUNDOFF_LIMITED)
  long evaluations = 0;  ///< objective calls by NLopt (the initial-point evaluation not counted)
  std::vector<double> initial_values, best_values;
  double initial_cost = 0, best_cost = 0;
  std::vector<double> initial_g, best_g;
  bool initial_feasible = true, best_feasible = true;
  std::vector<StageSummary> stages;
  std::vector<Evaluation> history;
  std::string BriefReport() const;
  Json ToJson() const;
};

using Objective = std::function<Point(const std::vector<double>& values)>;
using ScalarObjective = std::function<double(const std::vector<double>& values)>;
/// Called after each evaluation (from any thread, one call at a time): evaluations done, the
/// budget, the best point's cost and feasibility so far within the calling search.
using Progress = std::function<void(long done, long budget, double best_cost, bool best_feasible)>;

/// Minimises `objective` from `initial` (inside the bounds). The objective must be safe to call
/// from several threads at once when starts > 1. An exception thrown by the objective stops
/// NLopt and is rethrown unchanged. Throws RunError if NLopt fails before any evaluation.
/// `collective`: the objective is a collective of several MPI ranks (core/dist.hpp: every rank
/// must call it with the same values in the same order), so the searches of a stage run one
/// after another on the calling thread; the result is the same as with parallel searches.
TuneSummary Minimize(const TuningOptions& options, const std::vector<double>& initial,
                     const Objective& objective, const Progress& progress = nullptr, bool collective = false);
/// Unconstrained form: J only.
TuneSummary Minimize(const TuningOptions& options, const std::vector<double>& initial,
                     const ScalarObjective& objective);

}  // namespace koopctl::tune
