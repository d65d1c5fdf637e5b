#pragma once
// The problem file of the tune module's tests (PID and FOSMC on the paper's arm, short runs).

#include <string>

namespace koopctl::testing {

inline const std::string kTunePidProblem = std::string(KOOPCTL_SOURCE_DIR) + "/problems/tune_pid.json";

}  // namespace koopctl::testing
