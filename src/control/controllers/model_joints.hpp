#pragma once
// Where a Koopman model keeps the joint-space columns a controller reads (q1..qN, dq1..dqN,
// tau1..tauN, in any order): KFOSMC and koopman_mpc both map them once, when they are built.

#include <algorithm>
#include <string>
#include <vector>

#include "koopctl/core/error.hpp"

namespace koopctl::control::internal {

/// The index of `name` in the model's `names` (its states or inputs, `what`). Throws InputError
/// naming `where` and what controller `who` on `joints` joints needs otherwise.
inline int ModelIndexOf(const std::vector<std::string>& names, const std::string& name, const std::string& where,
                        const char* what, const char* who, int joints) {
  const auto it = std::find(names.begin(), names.end(), name);
  KOOPCTL_THROW_UNLESS(it != names.end(), where << ": the Koopman model has no " << what << " \"" << name << "\"; "
                                                << who << " on " << joints << " joints needs states q1..q" << joints
                                                << ", dq1..dq" << joints << " and inputs tau1..tau" << joints);
  return static_cast<int>(it - names.begin());
}

}  // namespace koopctl::control::internal
