#pragma once
// `koopctl identify` and `koopctl validate`, and the `identify` half of an inline KFOSMC recipe.

#include <filesystem>
#include <string>
#include <vector>

#include "koopctl/core/config.hpp"
#include "koopctl/koopman/config.hpp"
#include "koopctl/koopman/identify.hpp"
#include "koopctl/koopman/trajectories.hpp"

namespace koopctl::app {

/// The state and input columns a config asks for; without `state` the arm's q1,q2,dq1,dq2, and
/// without `input` tau1,tau2 (none for edmd).
std::vector<std::string> StateColumns(const koopman::IdentifyConfig& config);
std::vector<std::string> InputColumns(const koopman::IdentifyConfig& config);

/// The model JSON (contract) with the fit's diagnostics under "fit".
Json ModelReport(const koopman::IdentifyResult& result);

struct IdentifyArgs {
  std::vector<std::filesystem::path> data;
  std::filesystem::path config;
  std::filesystem::path out;
};
/// Fits and writes the model atomically. Returns the model JSON.
Json Identify(const IdentifyArgs& args);

struct ValidateArgs {
  std::filesystem::path model;
  std::vector<std::filesystem::path> data;
  int horizon = 1;
  std::filesystem::path out;
};
/// N-step prediction errors (rmse, nrmse per state) written atomically. Returns the report.
Json Validate(const ValidateArgs& args);

}  // namespace koopctl::app
