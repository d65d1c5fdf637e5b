#pragma once
// N-step prediction error of a model on trajectory data.
//
// For every start index k (k >= delay()) with k + N inside its episode: lift x̃_k once, roll
// z <- A z + B φ(x̂, u_{k+j}), x̂ = C z, for j = 0..N-1 with the recorded inputs, and compare
// x̂ = C z to x_{k+N}. Per state: rmse over all windows, nrmse = rmse / std of that state over all
// samples of the data (population std; a constant state gives nrmse = rmse).
// Several horizons are one pass: each window is rolled once to the longest horizon that fits its
// episode and compared at every horizon asked, in the same order of operations as a
// single-horizon call (so the numbers are identical to separate calls).
// Throws InputError if a horizon is < 1, the data's state/input names do not match the model, or
// no episode is long enough for one window of the shortest horizon.

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

#include "koopctl/koopman/model.hpp"
#include "koopctl/koopman/trajectories.hpp"

namespace koopctl::koopman {

struct HorizonError {
  int horizon = 0;
  VectorX rmse, nrmse;  ///< per state
  long windows = 0;
};

struct ValidationResult {
  int horizon = 0;  ///< the first horizon asked (the single-horizon contract's keys)
  std::vector<std::string> names;
  VectorX rmse, nrmse;
  long windows = 0;
  std::vector<HorizonError> per_horizon;  ///< every horizon, in the order asked
  /// {"horizon", "names", "rmse", "nrmse", "windows"} of the first horizon, plus "horizons" and
  /// "per_horizon": [{"horizon", "rmse", "nrmse", "windows"}, ...].
  nlohmann::json ToJson() const;
};

/// Called for every window and horizon: episode, start index k, horizon h, the prediction of
/// x_{k+h} and the recorded x_{k+h}.
using PredictionSink =
    std::function<void(size_t episode, long start, int horizon, const VectorX& predicted, const VectorX& truth)>;

ValidationResult Validate(const KoopmanModel& model, const Trajectories& data, int horizon);
/// `distributed` (under mpirun; every rank holds the same data, and no sink): each rank predicts a
/// block of the episodes, and every rank gets the whole result, the same bits as one process.
ValidationResult Validate(const KoopmanModel& model, const Trajectories& data, const std::vector<int>& horizons,
                          const PredictionSink& sink = {}, bool distributed = false);

/// "10", "1,10,50" or "1:50" (every integer from 1 to 50; "a:b:s" steps by s). Throws InputError
/// naming `key` for anything else or a horizon < 1.
std::vector<int> ParseHorizons(const std::string& text, const std::string& key = "--horizon");

}  // namespace koopctl::koopman
