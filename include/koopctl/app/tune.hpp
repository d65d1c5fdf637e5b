#pragma once
// `koopctl tune PROBLEM.json --controller NAME [--budget N] [--seed S] [--set path=value]... --out DIR`
//
// Tunes the gains of one controller of a problem with NLopt (tune/tuner.hpp) against the cost of
// tune/cost.hpp summed over the problem's scenarios (tune/scenarios.hpp). One evaluation at the
// parameter values θ builds the problem JSON as
//   file → --set overrides → tuning.set → scenario's set → controllers.NAME.<key> = θ_i
// and runs app::RunController on it; nothing is cached between evaluations and no file is written
// during tuning, so the same inputs and seed give the same bytes of output.
//
// Writes atomically, after all input is validated (InputError, exit 2, writes nothing):
//   DIR/tune.json           settings, parameters (bounds, initial, best), per-scenario cost terms
//                           at the initial and the best point, NLopt status, history
//   DIR/tuned_problem.json  the problem (overrides and tuning.set applied) with the best values;
//                           relative file paths re-based to DIR, so that
//                           `koopctl simulate DIR/tuned_problem.json --controllers NAME` repeats
//   DIR/report.json, DIR/NAME.csv  that run, as `simulate` writes it
// An inline KFOSMC model recipe is not supported here (it would re-identify at every evaluation):
// tune a kfosmc controller whose `model` is a file.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "koopctl/core/config.hpp"
#include "koopctl/tune/cost.hpp"
#include "koopctl/tune/scenarios.hpp"
#include "koopctl/tune/tuner.hpp"

namespace koopctl::app {

struct TuneArgs {
  std::filesystem::path problem;
  std::string controller;
  std::optional<long> budget;          ///< replaces tuning.budget
  std::optional<std::uint64_t> seed;   ///< replaces tuning.seed
  std::vector<std::string> overrides;  ///< --set path=value
  std::filesystem::path out;
};

/// A problem's tuning task, read and validated: the objective Tune() hands to NLopt.
class TuningProblem {
 public:
  /// Reads the problem, the `cost`, `tuning` and `scenarios` blocks, and checks that the problem
  /// builds at the initial point, in every scenario, and at each parameter's bounds.
  static TuningProblem Load(const TuneArgs& args);

  struct Evaluation {
    double cost = 0;                        ///< Σ_s weight_s · J_s
    std::vector<tune::CostTerms> scenarios;  ///< J_s term by term, in scenario order
  };
  /// Simulates every scenario at `values` (natural units, one per parameter).
  Evaluation Evaluate(const std::vector<double>& values) const;
  /// The problem (overrides and tuning.set applied, no scenario) with `values` set.
  Json WithValues(const std::vector<double>& values) const;

  const tune::TuningOptions& options() const { return options_; }
  const tune::CostOptions& cost() const { return cost_; }
  const std::vector<tune::Scenario>& scenarios() const { return scenarios_; }
  const std::vector<double>& initial() const { return initial_; }
  const std::string& controller() const { return controller_; }

 private:
  void SetValues(Json& problem, const std::vector<double>& values) const;
  std::filesystem::path path_;
  std::string controller_;
  Json base_;  ///< file + overrides + tuning.set
  tune::TuningOptions options_;
  tune::CostOptions cost_;
  std::vector<tune::Scenario> scenarios_;
  std::vector<double> initial_;
};

/// `koopctl tune`: writes the outputs above and returns tune.json.
Json Tune(const TuneArgs& args);

}  // namespace koopctl::app
