#pragma once
// `koopctl reproduce`: the seed paper's study, end to end.
//
// 1. `simulate` of the paper's problem (all its controllers) into DIR (report.json, trajectories,
//    the KFOSMC model identified from collected data).
// 2. The variants where the paper is wrong or silent (PAPER_NOTES): PID with acceleration output,
//    FOSMC with the printed equivalent control, with RL and with Caputo operators on every term,
//    FOSMC sampled at 1 ms, and the free arm's energy drift with each Coriolis term.
// 3. A table of the quantities the paper's figures show (error at 4 s, IAE, RMSE, peak and
//    integrated torque) beside each of its claims, with a verdict: DIR/claims.md, printed to
//    stdout, and DIR/reproduction.json.
// 4. The paper's figures (Figs. 3–6) from the report: DIR/figures (see plot.hpp).

#include <filesystem>

#include "koopctl/core/config.hpp"

namespace koopctl::app {

struct ReproduceArgs {
  std::filesystem::path problem = "problems/paper_2dof.json";
  std::filesystem::path out = "results/paper";
};

/// Returns the reproduction JSON (also written to out/reproduction.json).
Json Reproduce(const ReproduceArgs& args);

}  // namespace koopctl::app
