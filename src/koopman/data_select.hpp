#pragma once
// Internal: picks named columns of trajectory data, in the requested order.
#include <string>
#include <vector>

#include "koopctl/koopman/trajectories.hpp"

namespace koopctl::koopman::internal {

/// Episode matrices restricted to `names` (taken from the state columns for `states`, else from
/// the input columns). Throws InputError naming `key` and the missing column.
std::vector<MatrixX> SelectColumns(const Trajectories& data, const std::vector<std::string>& names, bool states,
                                   const std::string& key);

}  // namespace koopctl::koopman::internal
