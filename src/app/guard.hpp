#pragma once
// The one output guard of the commands that read a problem (io::GuardOutputs): every file the
// problem reads (the problem, its reference CSV, model files, also those that a tuning block's or
// a scenario's `set` brings in) against every path the command will write, before any work (an
// inline model recipe is work: it collects and identifies).

#include "koopctl/app/commands.hpp"
#include "koopctl/app/tune.hpp"

namespace koopctl::app::internal {

/// `simulate`: the folder, report.json, each selected controller's CSV and each inline recipe's
/// data CSV, its sidecar and its model. A controller named twice in --controllers is refused.
void GuardSimulate(const SimulateArgs& args);

/// `tune`: the folder against the problem's files under every override the run applies.
void GuardTune(const TuneArgs& args);

/// `sweep`: the folder against the problem's files (as overridden, and under each listed
/// scenario's `set`).
void GuardSweep(const Json& problem, const std::filesystem::path& path, const std::filesystem::path& out);

}  // namespace koopctl::app::internal
