#pragma once
// `koopctl identify` and `koopctl validate`, and the `identify` half of an inline KFOSMC recipe.

#include <filesystem>
#include <optional>
#include <ostream>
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

/// Throws InputError unless the data's mean step is the model's dt within its time tolerance: a
/// model predicts one dt per step, so data at another rate would be scored against the wrong
/// times. `model_source` names the model in the message.
void RequireModelStep(const koopman::Trajectories& data, const koopman::KoopmanModel& model,
                      const std::string& model_source);

/// The model JSON (contract) with the fit's diagnostics under "fit".
Json ModelReport(const koopman::IdentifyResult& result);

struct IdentifyArgs {
  std::vector<std::filesystem::path> data;
  std::filesystem::path config;
  std::filesystem::path out;
  std::ostream* log = nullptr;  ///< where the summary goes (the CLI: stderr unless --quiet)
  std::filesystem::path lifted; ///< if set: the lifted regressors as CSV (LiftedCsv) + FILE.json names
  std::optional<int> threads;   ///< worker threads (default: the core count); the model's bits do not depend on it
};

/// The lifted regressors of every usable sample, as the model lifts them: header
/// `episode,z0..z{p-1},phi0..phi{q-1}` (the names are in the sidecar: lifted names may repeat),
/// one row per sample k >= delay, so consecutive rows of an episode are a snapshot pair. For
/// checking the solve with another tool (numpy.linalg.lstsq, sklearn).
std::string LiftedCsv(const koopman::KoopmanModel& model, const koopman::Trajectories& data);
/// Fits and writes the model atomically, then writes IdentifyResult::Summary() to `log`.
/// Returns the model JSON. Under mpirun (core/dist.hpp) a collective: every rank reads the data
/// and sums its share of the snapshot pairs' chunks, rank 0 alone writes, and a failure on any
/// rank writes nothing and throws dist::Failure on every rank.
Json Identify(const IdentifyArgs& args);

struct ValidateArgs {
  std::filesystem::path model;
  std::vector<std::filesystem::path> data;
  std::vector<int> horizons{1};     ///< koopman::ParseHorizons("1,10,50" | "1:50")
  std::filesystem::path predictions;  ///< if set: CSV episode,start,horizon,t,<x>_pred...,<x>_true...
  std::filesystem::path out;
};
/// N-step prediction errors (rmse, nrmse per state, for every horizon in one pass) written
/// atomically, with the predictions CSV if asked (t = (start + horizon) dt from the episode's
/// first sample; the report's "predictions" names it relative to the report). Returns the report.
Json Validate(const ValidateArgs& args);

}  // namespace koopctl::app
