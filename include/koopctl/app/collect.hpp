#pragma once
// Data collection (`koopctl collect`, and the `collect` half of an inline KFOSMC model recipe).
//
// The problem's `collect` block (keys):
//   episodes (int), samples (per episode), sample_time [s], seed,
//   initial_state {q_min, q_max, dq_min, dq_max}   uniform draws per episode
//   set_point {q_min, q_max}                        the stabilizer's target, uniform per episode
//   stabilizer {kp, kd, gravity_compensation} | null
//   excitation {type: multisine|chirp|prbs|random, amplitude, ...} (control/controllers/excitation.hpp)
// Each episode is simulated on the problem's plant with the excitation torque held over each
// sample (zero-order hold, so the recorded τ_k is exactly what acted on [t_k, t_k+1)); episode k
// draws from the stream SubSeed(seed, k). The CSV follows the trajectory contract with an
// `episode` column and t restarting at 0 in each episode, header on the first line; the seed and
// the rest of the provenance go in the sidecar FILE.csv.json.

#include <filesystem>
#include <string>

#include "koopctl/core/config.hpp"
#include "koopctl/koopman/trajectories.hpp"
#include "koopctl/model/manipulator_plant.hpp"
#include "koopctl/sim/simulation.hpp"

namespace koopctl::app {

struct CollectedData {
  koopman::Trajectories data;  ///< states q1,q2,dq1,dq2; inputs tau1,tau2
  std::string csv;
  Json summary;                ///< episodes, samples, seed, sample_time
};

/// Reads and finishes `node` (a collect block). `integration` supplies the integrator settings.
/// Throws InputError for a bad block, RunError if an episode diverges.
CollectedData CollectData(const model::ManipulatorPlant& plant, ConfigNode& node,
                          const sim::SimOptions& integration);

struct CollectArgs {
  std::filesystem::path problem;
  std::vector<std::string> overrides;
  std::filesystem::path out;  ///< the CSV to write
};

/// The sidecar of a collected CSV: the summary (episodes, samples, sample_time, seed), the koopctl
/// version, the command and the problem file.
Json Provenance(const CollectedData& collected, const std::string& command, const std::string& problem);
/// FILE.csv -> FILE.csv.json.
std::filesystem::path SidecarPath(const std::filesystem::path& csv);

/// `koopctl collect`: writes the CSV and its sidecar atomically (both or neither); returns the summary.
Json Collect(const CollectArgs& args);

}  // namespace koopctl::app
