#pragma once
// `koopctl reproduce`: the seed paper's study, end to end, into DIR (default results/paper).
//
//  1. Reads and validates every input before anything runs: the paper's problem (it must have the
//     controllers pid, fosmc, kfosmc, kfosmc_model_space), the mismatch problem, the collect
//     problem and the identification config (by default payload_mismatch.json, arm_collect.json and
//     arm_identify.json beside the problem). Bad input: InputError (exit 2), DIR untouched.
//  2. The paper's runs (DIR/report.json, DIR/<run>.csv, the KFOSMC model identified from
//     collected data). The free arm is not among them: it is no tracking controller.
//  3. The three sliding laws side by side (corrected, shortcut, printed): DIR/laws/.
//  4. Variants where the paper is silent: PID with the other output reading, FOSMC with RL and
//     with Caputo operators everywhere, with a 50 N·m torque limit, and sampled at 1 ms.
//  5. FOSMC's control-period stability boundary, bisected to 2 µs.
//  6. The free arm's energy drift with each Coriolis term: DIR/energy.csv.
//  7. The identification study (reproduce_steps.hpp): DIR/identification/.
//  8. The mismatch experiment (payload_mismatch.json): DIR/mismatch/.
//  9. The tuning study (reproduce_steps.hpp): pid, fosmc and kfosmc tuned by the problem's
//     tuning blocks (50 N·m limit, saturation constraint), --tuning-budget evaluations each and a
//     fixed seed: DIR/tuning/. The problem must have tuning.pid, tuning.fosmc and tuning.kfosmc.
// 10. The claims (claims.hpp), each with criterion, measured values and a computed verdict.
// 11. Figures: DIR/figures (the paper's Figs. 3-6 without the free arm, the three laws' sliding
//     surfaces, mismatch tracking, energy, Koopman eigenvalues, a held-out prediction, the tuning
//     study's convergence), indexed in DIR/figures/figures.md.
// 12. DIR/reproduction.json and DIR/claims.md (also printed to stdout).
// 13. With `compare`: DIR against that committed tree (compare.hpp); the summary and every
//     difference go to stdout, and differences beyond the tolerance are a RunError (exit 1).
// Steps 2-9 compute in memory; their files are written together after step 9. The same inputs
// give the same bytes, at any thread count (no timings are written).

#include <filesystem>

#include "koopctl/app/compare.hpp"
#include "koopctl/core/config.hpp"

namespace koopctl::app {

inline constexpr long kDefaultTuningBudget = 40;

struct ReproduceArgs {
  std::filesystem::path problem = "problems/paper_2dof.json";
  std::filesystem::path out = "results/paper";
  /// Empty: the file of that name beside `problem`.
  std::filesystem::path mismatch, collect, identify;
  /// Evaluations per controller in the tuning study (step 9).
  long tuning_budget = kDefaultTuningBudget;
  /// Empty: no comparison. Else a committed tree (e.g. results/paper), not `out` itself.
  std::filesystem::path compare;
  Tolerance tolerance;
};

/// Returns the reproduction JSON (also written to out/reproduction.json).
Json Reproduce(const ReproduceArgs& args);

}  // namespace koopctl::app
