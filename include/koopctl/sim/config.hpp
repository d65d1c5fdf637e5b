#pragma once
// Problem-file blocks of the sim module (contract keys):
//   "initial_state": {"q": [2], "dq": [2]}
//   "reference": {"type": "sine", "amplitude", "frequency" [rad/s], "phase", "offset"}
//              | {"type": "constant", "value"} | {"type": "piecewise_linear", "file": CSV with
//                columns t, q1, q2 (path relative to the problem file)}
//   "disturbance": {"type": "none"} | {"type": "constant", "value"}
//              | {"type": "sine", "amplitude", "frequency", "phase"} | {"type": "step", "time", "value"}
//              | {"type": "noise", "stddev", "bandwidth" [rad/s], "components", "seed"}
//   "simulation": {"t_final", "control_period", "integrator": "rk4"|"dopri5", "max_step", "rtol",
//                  "atol", "max_velocity", "max_steps"}
// Each reader consumes and finishes its block; errors name the key.

#include <filesystem>
#include <memory>

#include "koopctl/core/config.hpp"
#include "koopctl/sim/disturbance.hpp"
#include "koopctl/sim/reference.hpp"
#include "koopctl/sim/simulation.hpp"

namespace koopctl::sim {

InitialState ReadInitialState(ConfigNode& node);
std::unique_ptr<Reference> MakeReference(ConfigNode& node, const std::filesystem::path& base_dir);
std::unique_ptr<Disturbance> MakeDisturbance(ConfigNode& node);
SimOptions ReadSimOptions(ConfigNode& node);

}  // namespace koopctl::sim
