#pragma once
// The studies `koopctl reproduce` runs besides the paper's problem, each a function that computes
// in memory and stages its files in an io::OutputSet (nothing is written until the caller commits).
// Exposed for tests (tests/app/reproduce_test.cpp).

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "koopctl/app/claims.hpp"
#include "koopctl/app/commands.hpp"
#include "koopctl/core/config.hpp"
#include "koopctl/io/output.hpp"

namespace koopctl::app {

/// One controller of a problem file under overrides: its report entry and trajectory CSV.
RunOutcome RunVariant(const std::filesystem::path& problem, const std::string& controller,
                      const std::vector<std::string>& overrides);

/// The control-period stability boundary of one controller: the largest period found stable over
/// the whole horizon and the smallest found to diverge, at most `tolerance` apart (bisection, with
/// the problem's period as the first guess, doubled or halved until the boundary is bracketed).
struct StabilityBoundary {
  double stable_period = 0, diverged_period = 0;
  int runs = 0;  ///< simulations it took
  Json ToJson() const;
};
/// Throws RunError if no bracket is found between 1 µs and 0.1 s.
StabilityBoundary BisectStability(const std::filesystem::path& problem, const std::string& controller,
                                  double tolerance = 2e-6);

/// The free arm's energy E(t) - E(0) over 10 s from q = (0.3, 0.2), q̇ = (0.1, -0.2) with each
/// Coriolis form (Dormand–Prince, rtol = atol = 1e-12, sampled every 10 ms): the largest |drift|
/// of each, and the CSV t, lagrange, paper (docs/paper_notes.md item 1).
struct EnergyStudy {
  double drift_lagrange = 0, drift_paper = 0;
  std::string csv;
};
EnergyStudy StudyEnergy();

/// The identification study: training and held-out data collected on the paper's arm by the
/// collect problem (held-out: the same block with seed + 1000 and a quarter of the episodes),
/// plain DMD (identity lift, inputs through B) and the recommended config fitted to the training
/// data, each validated on the held-out data at horizons 1, 10 and 50 with koopman::Validate, and
/// both models' 50-step predictions over held-out episode 0, restarted from the measured state
/// every 50 samples. Stages under `dir`:
/// train.csv, test.csv, dmd_model.json, edmdc_model.json, eigenvalues_<model>.csv (re, im) and
/// prediction.csv (t, truth and each model's rollout of q1, q2, dq1, dq2). Returns the JSON summary.
Json StudyIdentification(const std::filesystem::path& collect_problem, const std::filesystem::path& identify_config,
                         const std::filesystem::path& dir, io::OutputSet& out);

/// The horizons of the identification study, and the one of its prediction figure.
inline const std::vector<int> kStudyHorizons{1, 10, 50};
inline constexpr int kPredictionHorizon = 50;

/// The tuning study: pid, fosmc and kfosmc of the paper's problem tuned as `koopctl tune` tunes
/// them (app::RunTuning: the problem's tuning blocks, with their tuning-only 50 N·m limit and
/// saturation constraint), with `budget` evaluations each and seed kTuningSeed. Stages under `dir`
/// what tune writes for each controller in `dir`/<controller>/ (tune.json without its wall times,
/// so that the bytes repeat) and convergence.csv: evaluation, then per controller the best
/// feasible cost so far over the paper gains' cost (empty before the first feasible point; the
/// last value holds after a run ends). Returns the summary: per controller the paper and tuned
/// points (values, cost, feasible, saturation time, applied and commanded peak torque).
Json StudyTuning(const std::filesystem::path& problem, long budget, const std::filesystem::path& dir,
                 io::OutputSet& out);

inline const std::vector<std::string> kTunedControllers{"pid", "fosmc", "kfosmc"};
inline constexpr std::uint64_t kTuningSeed = 1;

/// "Beyond the paper" (issue 21, src/app/reproduce_beyond.cpp): Koopman MPC, kept apart from the
/// paper's claims. Its weights and model recipe are the koopman_mpc blocks of `mpc` (the paper's
/// task) and `mismatch_mpc` (the mismatch problem), each placed into the problem it is compared on.
struct BeyondInputs {
  std::filesystem::path paper, mpc, mismatch, mismatch_mpc;
};
/// InputError unless both files have a controllers.koopman_mpc block (before anything runs).
void CheckMpcInputs(const std::filesystem::path& mpc_problem, const std::filesystem::path& mismatch_mpc_problem);
/// The MPC on `paper` under its tuning blocks' `set` (the 50 N·m limit), beside the tuned PID,
/// FOSMC and KFOSMC of `tuning` (StudyTuning's summary: reused, not tuned again) under the tuning
/// study's cost; and on `mismatch` (its recipe identifies the model on the true arm) beside the
/// FOSMC of `mismatch_report` (the reproduction's mismatch runs). Stages under `dir`
/// paper_task/ and payload_mismatch/ (report.json without wall times, koopman_mpc.csv,
/// koopman_mpc_model.json). Returns the summary with its computed claims (mpc_within_limit,
/// mpc_cost, mpc_payload_mismatch).
Json StudyBeyond(const BeyondInputs& in, const Json& tuning, const Json& mismatch_report,
                 const std::filesystem::path& dir, io::OutputSet& out);
/// claims.md's "Beyond the paper" section (after the paper's claims and tables) from that summary.
std::string BeyondMarkdown(const Json& beyond);
/// mpc_within_limit: holds iff every joint's saturation time is 0 and max |commanded τ| <= its limit.
Claim MpcWithinLimit(const std::vector<double>& limit, const std::vector<double>& saturation_time,
                     const std::vector<double>& max_commanded);
/// mpc_cost: holds iff the MPC's cost is at most the lowest of the tuned (name, cost) pairs.
Claim MpcCost(double mpc, const std::vector<std::pair<std::string, double>>& tuned);
/// mpc_payload_mismatch: holds iff the MPC's joint-1 RMSE is at most FOSMC's (nominal model).
Claim MpcMismatch(double mpc_rmse_q1, double fosmc_rmse_q1);

/// Everything `reproduce` measured, held in memory until the summary is written.
struct Reproduction {
  std::filesystem::path problem;
  std::string pid_other_output;  ///< "acceleration" or "torque": the reading the problem's PID does not use
  Json report;                   ///< the paper's runs (report.json)
  Json laws;                     ///< the three sliding laws (laws/report.json)
  Json variants;                 ///< run summaries by name
  StabilityBoundary boundary;
  EnergyStudy energy;
  Json identification;  ///< StudyIdentification's summary
  Json mismatch;        ///< the mismatch problem's report (mismatch/report.json)
  Json tuning;          ///< StudyTuning's summary
  Json beyond;          ///< StudyBeyond's summary (null: not run)
  std::vector<Claim> claims;
  Json figures;  ///< [{name, png, script, caption}]
};

/// reproduction.json: the claims, variants, laws, boundary, energy, identification, mismatch and
/// figures (no timings: the same inputs give the same bytes).
Json ReproductionJson(const Reproduction& r);
/// claims.md: the claims (criterion, measured, verdict), then the tables. Sections that README.md
/// repeats are fenced by <!-- begin:NAME --> / <!-- end:NAME --> (tests/app/readme_test.cpp).
std::string ClaimsMarkdown(const Reproduction& r);

}  // namespace koopctl::app
