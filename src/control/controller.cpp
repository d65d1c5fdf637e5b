#include "koopctl/control/controller.hpp"

#include "koopctl/core/config.hpp"
#include "koopctl/core/error.hpp"

namespace koopctl::control {

void Controller::SetGain(const std::string& name, int, double, const std::string& where) {
  std::string list;
  for (const auto& g : GainNames()) list += (list.empty() ? "" : ", ") + g;
  const std::string near = NearestWord(name, GainNames());
  KOOPCTL_THROW(where << "." << name << ": not a gain of a " << type() << " controller (gains: "
                      << (list.empty() ? "none" : list) << ")"
                      << (near.empty() ? "" : "; did you mean \"" + near + "\"?"));
}

void SetJointGain(Vec2& gain, int joint, double value) {
  KOOPCTL_DEMAND(joint < 2);
  if (joint < 0) {
    gain.setConstant(value);
  } else {
    gain[joint] = value;
  }
}

}  // namespace koopctl::control
