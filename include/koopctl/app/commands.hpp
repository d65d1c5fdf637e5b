#pragma once
// The koopctl commands as library functions: main() parses the command line and calls these, and
// tests call them directly. Each validates all input before it writes anything, and writes its
// outputs atomically (io::OutputSet). Bad input throws InputError (exit 2), a run that cannot
// complete throws RunError (exit 1).

#include <filesystem>
#include <string>
#include <vector>

#include "koopctl/core/config.hpp"
#include "koopctl/io/output.hpp"
#include "koopctl/io/problem.hpp"

namespace koopctl::app {

struct SimulateArgs {
  std::filesystem::path problem;
  std::vector<std::string> controllers;  ///< subset by name; empty = all
  std::vector<std::string> overrides;    ///< --set path=value
  std::filesystem::path out;             ///< output folder
  /// When not null, the problem itself (overrides not yet applied); `problem` then only names it
  /// in messages and anchors its relative paths.
  Json problem_json;
};

/// One closed-loop run of a problem's controller, with its metrics (the report's `runs` entry).
struct RunOutcome {
  Json summary;             ///< name, type, status, t_end, message, metrics, trajectory
  std::string trajectory;   ///< CSV text
};

/// Simulates one controller of a loaded problem.
RunOutcome RunController(const io::Problem& problem, io::NamedController& controller);

/// What `simulate` writes, staged: the report and every file (report.json, <run>.csv, and the
/// data and model of inline KFOSMC recipes), keyed by their paths under `out`.
struct SimulateOutput {
  Json report;
  io::OutputSet files;
};
/// Loads, validates and runs everything, writing nothing.
SimulateOutput RunSimulation(const SimulateArgs& args);

/// `koopctl simulate`: writes out/report.json and out/<run>.csv. Returns the report.
Json Simulate(const SimulateArgs& args);

/// As Simulate, but stages the files in `out` for the caller to commit (`reproduce` writes
/// nothing before all of its runs are done).
Json SimulateInto(const SimulateArgs& args, io::OutputSet& out);

}  // namespace koopctl::app
