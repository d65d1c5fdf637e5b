#pragma once
// The one factory that builds every controller from its problem-file block. Types (contract):
//   "pid"    kp, ki, kd (number or [2]), output "torque"|"acceleration", integral_limit, model
//   "fosmc"  alpha, beta, kr (number or [2]), mu, variant "corrected"|"paper",
//            fractional {method "exact"|"fast" (default "fast"), tolerance, form}, model
//   "kfosmc" the fosmc keys, mode "arm"|"model_space", regularization, torque_limit (default: none,
//            the plant's limit clips the command), and model: a model file
//            (JSON, path relative to the problem) or an inline recipe {"collect": {...},
//            "identify": {...}} that the caller runs first (ControllerContext::build_model)
//   "none"   zero torque
// `model` is the controller's nominal plant (a plant block); it defaults to the simulated plant,
// so that model mismatch is a one-key change. `form` is "rl", "caputo", or
// {"derivative": ..., "integral": ...} (see fosmc.hpp).

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "koopctl/control/controller.hpp"
#include "koopctl/core/config.hpp"
#include "koopctl/koopman/model.hpp"
#include "koopctl/model/manipulator_plant.hpp"

namespace koopctl::control {

struct ControllerContext {
  std::shared_ptr<const model::ManipulatorPlant> plant;  ///< the simulated plant
  double control_period = 1e-4;
  double t_final = 20;
  std::filesystem::path base_dir;  ///< relative file paths in the block are resolved here
  /// Runs an inline model recipe (node = the kfosmc block's `model`); null: recipes are refused.
  /// The model is identified on `plant` (the simulated, true plant).
  std::function<std::shared_ptr<const koopman::KoopmanModel>(ConfigNode& recipe,
                                                             const model::ManipulatorPlant& plant)>
      build_model;
};

/// Every registered type, for messages and the contract test.
std::vector<std::string> ControllerTypes();

/// Reads and finishes `spec`. Throws InputError naming the key.
std::unique_ptr<Controller> MakeController(ConfigNode& spec, const ControllerContext& context);

}  // namespace koopctl::control
