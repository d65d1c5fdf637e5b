#pragma once
// Scenario sets: the tuned gains must do well on several variants of a problem (payload,
// friction, disturbance, initial state), not only the nominal one. The `scenarios` block is a
// list, or an object with a list, a seeded sample, or both:
//
//   "scenarios": [{"name": "nominal"},
//                 {"name": "payload", "weight": 0.5, "set": ["plant.m2=1.5", "disturbance.type=none"]}]
//   "scenarios": {"list": [...as above...],
//                 "sample": {"count": 8, "seed": 3,
//                            "ranges": {"plant.m2": [0.8, 1.6],
//                                       "initial_state.q": [[1.2, 0.5], [1.9, 1.0]]}}}
//
// `set` entries are `--set`-style overrides (io::ApplyOverride) applied on top of the problem;
// `weight` (default 1, >= 0) weighs the scenario's cost J_s in the aggregate (tune/aggregate.hpp).
// A sampled scenario k (name "sample_k", weight 1) draws each range in the order written, each
// component uniformly on [lo, hi], from Rng(SubSeed(seed, k)) (core/random.hpp: the same numbers
// with every standard library), and becomes a list of overrides "path=value", so that the drawn
// scenarios are written out and can be re-run with `koopctl simulate --set`. A range is
// [lo, hi] for a number or [[lo...], [hi...]] for an array (e.g. a per-joint pair).
// Without the block there is one scenario, "nominal", weight 1, with no overrides.

#include <cstdint>
#include <string>
#include <vector>

#include "koopctl/core/config.hpp"

namespace koopctl::tune {

struct Scenario {
  std::string name = "nominal";
  double weight = 1;
  std::vector<std::string> set;  ///< path=value overrides
  bool sampled = false;
  Json ToJson() const;
};

/// The sampling part of a scenario block, as read (for tune.json).
struct ScenarioSample {
  long count = 0;
  std::uint64_t seed = 0;
  Json ranges = Json::object();
  Json ToJson() const { return {{"count", count}, {"seed", seed}, {"ranges", ranges}}; }
};

struct ScenarioSet {
  std::vector<Scenario> scenarios;
  ScenarioSample sample;  ///< count 0 when nothing was sampled
};

/// Reads the `scenarios` block (`block` may be null: one nominal scenario) and draws its sample.
/// Names must be unique and the weights must not all be zero; InputError names
/// `source: scenarios...key` (e.g. an inverted range, lo > hi).
ScenarioSet ReadScenarios(const Json* block, const std::string& source);

}  // namespace koopctl::tune
