#pragma once
// Scenario sets: the tuned gains must do well on several variants of a problem (payload,
// disturbance, control period), not only the nominal one.
//
//   "scenarios": [{"name": "nominal"},
//                 {"name": "payload", "weight": 0.5, "set": ["plant.m2=1.5", "disturbance.type=none"]}]
//
// `set` entries are `--set`-style overrides (io::ApplyOverride) applied on top of the problem;
// `weight` (default 1, >= 0) multiplies the scenario's cost J_s (tune/cost.hpp), and the tuner
// minimises Σ_s weight_s · J_s. Without the block there is one scenario, "nominal", weight 1,
// with no overrides: the problem itself.

#include <string>
#include <vector>

#include "koopctl/core/config.hpp"

namespace koopctl::tune {

struct Scenario {
  std::string name = "nominal";
  double weight = 1;
  std::vector<std::string> set;  ///< path=value overrides
  Json ToJson() const;
};

/// Reads the `scenarios` block (`block` may be null: one nominal scenario). Names must be unique
/// and the weights must not all be zero; InputError names `source: scenarios[i].key`.
std::vector<Scenario> ReadScenarios(const Json* block, const std::string& source);

}  // namespace koopctl::tune
