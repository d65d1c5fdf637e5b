#pragma once
// `koopctl sweep PROBLEM.json [--controllers a,b,c] [--scenarios N] [--seed S] [--threads T]
//                [--quiet] [--set path=value]... --out DIR`
//
// A Monte Carlo robustness study: every controller of the problem (or the --controllers subset)
// runs on every scenario of the problem's `scenarios` block (tune/scenarios.hpp: the listed
// scenarios, then the sampled ones; --scenarios and --seed replace scenarios.sample.count and
// .seed, and then need a `sample` block with its ranges). Each run is a closed-loop simulation
// with the metrics accumulator and no recorded trajectory (as `tune` evaluates, tune/cost.hpp for
// the cost), so that only one row of numbers per run is kept: 10,000 scenarios need no memory for
// trajectories. A KFOSMC with an inline model recipe is identified once, on the nominal plant,
// and that model controls every scenario's plant (as `tune` does): the study asks how a model
// identified on the nominal arm copes with the varied arm.
//
// Work is split twice, and the result is the same bytes for every split: over MPI ranks (under
// mpirun or srun, core/dist.hpp: each rank runs a contiguous block of scenarios, and rank 0
// gathers the rows in scenario order and alone writes), and within a rank over --threads oneTBB
// threads (default: the cores this process may use), each run into its own slot. Statistics are
// computed serially on rank 0 in scenario order. Wall times go to stderr, never into the files.
//
// Writes atomically (io::OutputSet), after all input is validated (InputError, exit 2, writes
// nothing; under MPI a failure on any rank makes every rank exit with that rank's message):
//   DIR/scenarios.csv   one row per scenario x controller, scenario-major: scenario (index), name,
//                       controller, the sampled draws (one column per range component: plant.m2,
//                       initial_state.q_1, ...; empty for listed scenarios), status, t_end, cost
//                       and its terms, and every metric (report/metrics.hpp: per joint
//                       iae_1, iae_2, ..., error_at_<t>_<j>, duration); empty where a run has no
//                       value (a diverged run before an error time)
//   DIR/box_<metric>.gp, .png   box plots (gnuplot, through app::plot's renderer): one box per
//                       controller and joint, over the runs that completed
//   DIR/NAME_model.json the model an inline recipe identified
//   DIR/summary.json    (last: the set's mark) the inputs, the seed, the scenarios' sample, per
//                       controller the runs, how many diverged, and per column n, mean, std
//                       (sample, n - 1), p5, p50, p95 (linear between order statistics, as numpy's
//                       default) and worst (the largest value; for the signed error_at, the
//                       largest |e|). The cost columns count every run (a diverged run costs the
//                       penalty); metrics count the runs that completed.
// Progress (rank 0's share) on stderr; --quiet silences it.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "koopctl/core/config.hpp"

namespace koopctl::app {

struct SweepArgs {
  std::filesystem::path problem;
  std::vector<std::string> controllers;  ///< subset by name; empty = all
  std::optional<long> scenarios;         ///< replaces scenarios.sample.count
  std::optional<std::uint64_t> seed;     ///< replaces scenarios.sample.seed
  std::vector<std::string> overrides;    ///< --set path=value
  std::filesystem::path out;
  std::optional<int> threads;            ///< oneTBB threads per rank; default the core count
  bool quiet = false;                    ///< no progress on stderr
};

/// `koopctl sweep`: on rank 0 writes the outputs above and returns summary.json; on other ranks
/// returns null after contributing their rows.
Json Sweep(const SweepArgs& args);

}  // namespace koopctl::app
