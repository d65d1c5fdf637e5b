#include "koopctl/model/plant_config.hpp"

#include "koopctl/model/two_link_arm.hpp"

namespace koopctl::model {

std::unique_ptr<ManipulatorPlant> MakePlant(ConfigNode& node) {
  node.String("type", "two_link_arm", {"two_link_arm"});
  TwoLinkArmParams p;
  p.m1 = node.Number("m1", p.m1, Range::Positive());
  p.m2 = node.Number("m2", p.m2, Range::Positive());
  p.l1 = node.Number("l1", p.l1, Range::Positive());
  p.l2 = node.Number("l2", p.l2, Range::Positive());
  p.g = node.Number("g", p.g, Range::NonNegative());
  p.coriolis = node.String("coriolis", "lagrange", {"lagrange", "paper"}) == "paper"
                   ? CoriolisForm::kPaper
                   : CoriolisForm::kLagrange;
  auto plant = std::make_unique<TwoLinkArm>(p);
  plant->set_torque_limit(node.OptionalJoint("torque_limit", Range::Positive()));
  if (node.Has("friction")) {
    ConfigNode f = node.Child("friction");
    FrictionParams friction;
    friction.viscous = f.Joint("viscous", friction.viscous, Range::NonNegative());
    friction.coulomb = f.Joint("coulomb", friction.coulomb, Range::NonNegative());
    friction.smoothing_velocity =
        f.Number("smoothing_velocity", friction.smoothing_velocity, Range::Positive());
    f.Finish();
    plant->set_friction(friction);
  }
  node.Finish();
  return plant;
}

}  // namespace koopctl::model
