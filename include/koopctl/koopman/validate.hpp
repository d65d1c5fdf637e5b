#pragma once
// N-step prediction error of a model on trajectory data.
//
// For every start index k (k >= delay()) with k + N inside its episode: lift x̃_k once, roll
// z <- A z + B φ(x̂, u_{k+j}), x̂ = C z, for j = 0..N-1 with the recorded inputs, and compare
// x̂ = C z to x_{k+N}. Per state: rmse over all windows, nrmse = rmse / std of that state over all
// samples of the data (population std; a constant state gives nrmse = rmse).
// Throws InputError if horizon < 1, the data's state/input names do not match the model, or no
// episode is long enough for one window.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "koopctl/koopman/model.hpp"
#include "koopctl/koopman/trajectories.hpp"

namespace koopctl::koopman {

struct ValidationResult {
  int horizon = 0;
  std::vector<std::string> names;
  VectorX rmse, nrmse;
  long windows = 0;
  nlohmann::json ToJson() const;
};

ValidationResult Validate(const KoopmanModel& model, const Trajectories& data, int horizon);

}  // namespace koopctl::koopman
