#pragma once
// τ = 0: the free arm, for energy checks and data collection.

#include "koopctl/control/controller.hpp"

namespace koopctl::control {

class ZeroTorque final : public Controller {
 public:
  Vec2 Compute(const ControlInput&) override { return Vec2::Zero(); }
  void Reset() override {}
  std::unique_ptr<Controller> Clone() const override { return std::make_unique<ZeroTorque>(); }
  std::string type() const override { return "none"; }
};

}  // namespace koopctl::control
