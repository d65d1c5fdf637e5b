#include "koopctl/model/plant_config.hpp"

namespace koopctl::model {

std::unique_ptr<ManipulatorPlant> MakePlant(const PlantSpec& spec) {
  const auto& arm = std::get<TwoLinkArmSpec>(spec);
  auto plant = std::make_unique<TwoLinkArm>(arm.params);
  plant->set_torque_limit(arm.torque_limit);
  if (arm.friction) plant->set_friction(*arm.friction);
  return plant;
}

std::unique_ptr<ManipulatorPlant> MakePlant(ConfigNode& node) {
  PlantSpec spec;
  schema::ReadPolymorphic(node, &spec, /*type_required=*/false);
  return MakePlant(spec);
}

}  // namespace koopctl::model
