#pragma once
// Trajectory data for identification and validation, already parsed (the io module reads CSV).
//
// Episode e is states[e] (samples x state_dim) and inputs[e] (samples x input_dim; 0 columns when
// there is no input), sampled uniformly every dt seconds. Snapshot pairs (x_k, x_{k+1}) are taken
// only inside an episode, never across two.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "koopctl/core/types.hpp"

namespace koopctl::koopman {

struct Trajectories {
  double dt = 0;  ///< uniform sample time (io checks uniformity)
  std::vector<std::string> state_names, input_names;
  std::vector<MatrixX> states;  ///< episode e: samples x state_dim
  std::vector<MatrixX> inputs;  ///< episode e: samples x input_dim (0 cols if no input)
  std::string source;           ///< file name(s), for messages
  /// How the timestamps were checked (io fills it): tolerance, mean_step, max_relative_deviation,
  /// resample; recorded in the model's fit.
  nlohmann::json time = nlohmann::json::object();

  /// Throws InputError (naming `source`) unless dt > 0, names match the column counts, every
  /// episode has matching state and input rows, and all values are finite.
  void Validate() const;
  /// Total samples over all episodes.
  long samples() const;
};

}  // namespace koopctl::koopman
