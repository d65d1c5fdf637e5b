#pragma once
// Builds a plant from its problem-file block (contract keys):
//   {"type": "two_link_arm", "m1", "m2", "l1", "l2", "g", "coriolis": "lagrange"|"paper",
//    "torque_limit": null | number | [2], "friction": {"viscous": ..., "coulomb": ...,
//    "smoothing_velocity": ...}}
// Missing keys take the paper's values (m = l = 1, g = 9.81, Lagrangian Coriolis, no friction,
// no limit).

#include <memory>

#include "koopctl/core/config.hpp"
#include "koopctl/model/manipulator_plant.hpp"

namespace koopctl::model {

/// Reads and finishes `node`. Throws InputError naming the key.
std::unique_ptr<ManipulatorPlant> MakePlant(ConfigNode& node);

}  // namespace koopctl::model
