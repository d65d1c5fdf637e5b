#pragma once
// The tuning task of a problem, built once and evaluated many times: the objective and the
// constraints that tune/tuner.hpp hands to NLopt.
//
// Load() reads the problem file, applies --set overrides, then `tuning.<controller>.set`, and
// builds every scenario (tune/scenarios.hpp) once: plant, reference, disturbance, simulation
// options and the controller. An evaluation at parameter values θ clones each scenario's
// controller, sets θ on it through Controller::SetGain (no JSON, no factory), and runs
// sim::Simulate with a metrics accumulator (no trajectory is recorded). The scenarios of one
// evaluation run in parallel (oneTBB, inside an isolated region so that a waiting thread never
// picks up an outer task such as another NLopt search); each run's J_s, metrics and constraint
// values land in their own slot, and the reduction (tune/aggregate.hpp, the constraints' max over
// scenarios) runs serially in scenario order: the result is the same for every thread count.
//
// A fractional controller's operators depend only on (order, period, horizon); the fast
// operators' compression is built once per (order, horizon) in a shared cache (fractional/
// soe.hpp) and shared by every clone, so only a new mu costs a compression.
//
// A KFOSMC with an inline model recipe is identified once, on the nominal plant (the recipe's
// data do not depend on the gains), and every scenario and evaluation reuses that model; the
// model is used as parsed back from its JSON (model_json()), so that the saved file reproduces
// the tuning exactly.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "koopctl/core/config.hpp"
#include "koopctl/io/problem.hpp"
#include "koopctl/report/metrics.hpp"
#include "koopctl/tune/cost.hpp"
#include "koopctl/tune/scenarios.hpp"
#include "koopctl/tune/tuner.hpp"

namespace koopctl::tune {

struct TuningInput {
  std::filesystem::path problem;
  std::string controller;
  std::optional<long> budget;          ///< replaces tuning.budget
  std::optional<std::uint64_t> seed;   ///< replaces tuning.seed
  std::vector<std::string> overrides;  ///< --set path=value
};

/// Runs an inline model recipe (collect + identify) on `plant`, integrating with `integration`;
/// returns the model as model JSON (io's model format, as `koopctl identify` writes it).
using ModelRecipeRunner =
    std::function<Json(ConfigNode& recipe, const model::ManipulatorPlant& plant, const sim::SimOptions& integration)>;

class TuningProblem {
 public:
  /// Reads the problem, the `cost`, `tuning` and `scenarios` blocks, builds every scenario, and
  /// checks that each parameter is a gain of the controller (Controller::GainNames) and that the
  /// controller accepts each bound. Throws InputError naming file and key. `recipes` runs an
  /// inline KFOSMC model recipe (null: recipes are refused).
  static TuningProblem Load(const TuningInput& input, const ModelRecipeRunner& recipes = nullptr);

  struct Evaluation {
    double cost = 0;                           ///< the aggregate of the J_s
    std::vector<CostTerms> scenarios;          ///< J_s term by term, in scenario order
    std::vector<report::Metrics> metrics;      ///< per scenario
    std::vector<std::vector<double>> values;   ///< per scenario, each constraint's metric value
    std::vector<double> g;                     ///< per constraint: max_s value - max
    Point AsPoint() const { return {cost, g}; }
  };
  /// Simulates every scenario at `values` (natural units, one per parameter). Thread-safe.
  Evaluation Evaluate(const std::vector<double>& values) const;
  /// Evaluate(values).AsPoint(), split over the MPI ranks when several run (core/dist.hpp):
  /// scenario s is simulated on rank s % ranks, each scenario's results are gathered to every
  /// rank, and the same serial reduction as Evaluate's gives the same bits. Collective then
  /// (every rank, same values, same order, main thread only); a failure on any rank throws
  /// dist::Failure on every rank. With one rank, Evaluate(values).AsPoint().
  Point EvaluatePoint(const std::vector<double>& values) const;
  /// Evaluate(values), split likewise, gathered to rank 0 alone: the whole Evaluation on rank 0,
  /// bit for bit (the other ranks get theirs partly filled). Collective as EvaluatePoint.
  Evaluation EvaluateOnRoot(const std::vector<double>& values) const;
  /// The problem (overrides and tuning.set applied, no scenario) with `values` set; the tuned
  /// controller's block is written through its schema declaration (all keys, defaults explicit).
  Json WithValues(const std::vector<double>& values) const;

  const TuningOptions& options() const { return options_; }
  const CostOptions& cost() const { return cost_; }
  const ScenarioSet& scenario_set() const { return scenarios_; }
  const std::vector<Scenario>& scenarios() const { return scenarios_.scenarios; }
  const std::vector<double>& initial() const { return initial_; }
  const std::string& controller() const { return controller_; }
  /// The identified model of an inline recipe (null when the controller has none).
  const Json& model_json() const { return model_json_; }
  /// How many times a model recipe was run (0 or 1).
  int identifications() const { return identifications_; }

 private:
  void ReadInitialValues();
  void CheckGains(const control::Controller& prototype) const;
  void SetValues(Json& problem, const std::vector<double>& values) const;
  void SetGains(control::Controller& controller, const std::vector<double>& values) const;
  void RunScenario(size_t s, const std::vector<double>& values, Evaluation& e) const;
  void Reduce(Evaluation& e) const;
  Evaluation EvaluateSpread(const std::vector<double>& values, bool to_all) const;
  std::filesystem::path path_;
  std::string controller_;
  Json base_;  ///< file + overrides + tuning.set
  TuningOptions options_;
  CostOptions cost_;
  ScenarioSet scenarios_;
  std::vector<io::Problem> built_;  ///< one per scenario, controller included
  std::vector<double> error_after_;
  std::vector<double> initial_;
  Json model_json_;
  int identifications_ = 0;
  int joints_ = 0;  // the plant's, known once the nominal problem is built
};

}  // namespace koopctl::tune
