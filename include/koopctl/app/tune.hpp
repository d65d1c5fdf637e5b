#pragma once
// `koopctl tune PROBLEM.json --controller NAME [--budget N] [--seed S] [--threads N] [--quiet]
//               [--set path=value]... --out DIR`
//
// Tunes the gains of one controller of a problem with NLopt (tune/tuner.hpp) against the cost of
// tune/cost.hpp aggregated over the problem's scenarios (tune/aggregate.hpp, tune/scenarios.hpp),
// under the constraints of tune/constraints.hpp. The task is built once (tune/evaluator.hpp) and
// evaluated on a oneTBB pool of --threads threads (default: the core count); the results do not
// depend on the thread count, bit for bit. Nothing is written during tuning.
//
// Writes atomically, after all input is validated (InputError, exit 2, writes nothing):
//   DIR/tune.json           settings, the scenarios (sampled ones as drawn), parameters (bounds,
//                           initial, best), constraints (value at the initial and best points,
//                           satisfied), per-scenario cost terms at both points, NLopt status
//                           (INFEASIBLE when no point met the constraints: exit 0, reported),
//                           history, identifications; wall times only under "timing"
//   DIR/tuned_problem.json  the problem (overrides and tuning.set applied) with the best values;
//                           relative file paths re-based to DIR, so that
//                           `koopctl simulate DIR/tuned_problem.json --controllers NAME` repeats
//   DIR/NAME_model.json     the model an inline KFOSMC recipe identified (once, before tuning);
//                           tuned_problem.json points at it
//   DIR/report.json, DIR/NAME.csv  the tuned nominal run, as `simulate` writes it
// Progress: on a terminal (stderr), one line updated in place; --quiet silences it.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "koopctl/core/config.hpp"
#include "koopctl/io/output.hpp"
#include "koopctl/model/manipulator_plant.hpp"
#include "koopctl/sim/simulation.hpp"

namespace koopctl::app {

struct TuneArgs {
  std::filesystem::path problem;
  std::string controller;
  std::optional<long> budget;          ///< replaces tuning.budget
  std::optional<std::uint64_t> seed;   ///< replaces tuning.seed
  std::vector<std::string> overrides;  ///< --set path=value
  std::filesystem::path out;
  std::optional<int> threads;          ///< pool size; default the core count
  bool quiet = false;                  ///< no progress line
};

/// An inline KFOSMC model recipe ({"collect", "identify"}) run on `plant` as `koopctl simulate`
/// runs it (collecting with the problem's `integration` options); returns the model JSON
/// (tune::ModelRecipeRunner).
Json RunModelRecipe(ConfigNode& recipe, const model::ManipulatorPlant& plant, const sim::SimOptions& integration);

/// `koopctl tune`: writes the outputs above and returns tune.json.
/// What `tune` writes, staged: tune.json's content, the tuned problem, and every file under `out`.
struct TuneOutput {
  Json result;
  Json tuned_problem;
  io::OutputSet files;
};
/// Tunes and builds every output, writing nothing.
TuneOutput RunTuning(const TuneArgs& args);

Json Tune(const TuneArgs& args);

}  // namespace koopctl::app
