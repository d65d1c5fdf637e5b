#pragma once
// A plant's problem-file block (contract keys):
//   {"type": "two_link_arm", "m1", "m2", "l1", "l2", "g", "coriolis": "lagrange"|"paper",
//    "torque_limit": null | number | [2], "friction": {"viscous": ..., "coulomb": ...,
//    "smoothing_velocity": ...}}
// Missing keys take the paper's values (m = l = 1, g = 9.81, Lagrangian Coriolis, no friction,
// no limit): the members' initial values, declared once in Serialize (core/schema.hpp).

#include <memory>
#include <optional>
#include <variant>

#include "koopctl/core/schema.hpp"
#include "koopctl/model/manipulator_plant.hpp"
#include "koopctl/model/two_link_arm.hpp"

namespace koopctl::model {

struct TwoLinkArmSpec {
  static constexpr const char* kType = "two_link_arm";
  TwoLinkArmParams params;
  std::optional<Vec2> torque_limit;      ///< none: unlimited
  std::optional<FrictionParams> friction;  ///< none: frictionless
  template <class Archive>
  void Serialize(Archive* a) {
    params.Serialize(a);
    a->Visit(schema::Nvp("torque_limit", &torque_limit, "symmetric torque limit per joint [N·m]; null: none")
                 .In(Range::Positive()));
    a->Visit(schema::Nvp("friction", &friction, "joint friction; absent: none"));
  }
};

/// Every plant type (the "type" key selects one).
using PlantSpec = std::variant<TwoLinkArmSpec>;

std::unique_ptr<ManipulatorPlant> MakePlant(const PlantSpec& spec);
/// Reads and finishes `node` (a plant block). Throws InputError naming the key.
std::unique_ptr<ManipulatorPlant> MakePlant(ConfigNode& node);

}  // namespace koopctl::model
