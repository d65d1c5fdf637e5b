#include "koopctl/control/factory.hpp"

#include <cmath>

#include "koopctl/control/controllers/fosmc.hpp"
#include "koopctl/control/controllers/pid.hpp"
#include "koopctl/control/controllers/zero_torque.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/model/plant_config.hpp"

namespace koopctl::control {
namespace {

std::shared_ptr<const model::ManipulatorPlant> NominalModel(ConfigNode& spec,
                                                            const ControllerContext& context) {
  if (!spec.Optional("model")) return context.plant;
  ConfigNode node = spec.Child("model");
  return model::MakePlant(node);
}

fractional::Form ReadForm(ConfigNode& node, const std::string& key, fractional::Form fallback) {
  if (!node.Optional(key)) return fallback;
  return fractional::ParseForm(node.String(key, std::nullopt), node.Where(key));
}

void ReadFractional(ConfigNode& spec, FosmcParams& p, const ControllerContext& context) {
  p.fractional.max_samples = static_cast<long>(std::ceil(context.t_final / context.control_period)) + 1;
  if (!spec.Optional("fractional")) return;
  ConfigNode f = spec.Child("fractional");
  p.fractional.method =
      fractional::ParseMethod(f.String("method", fractional::ToString(p.fractional.method)), f.Where("method"));
  p.fractional.tolerance = f.Number("tolerance", p.fractional.tolerance, Range::Open(0, 1));
  const Json* form_value = f.Optional("form");
  if (form_value && form_value->is_object()) {
    ConfigNode form = f.Child("form");
    p.derivative_form = ReadForm(form, "derivative", p.derivative_form);
    p.integral_form = ReadForm(form, "integral", p.integral_form);
    form.Finish();
  } else if (form_value) {
    p.derivative_form = p.integral_form = ReadForm(f, "form", p.derivative_form);
  }
  f.Finish();
}

std::unique_ptr<Controller> MakePid(ConfigNode& spec, const ControllerContext& context) {
  PidParams p;
  p.kp = spec.Joint("kp", p.kp, Range::NonNegative());
  p.ki = spec.Joint("ki", p.ki, Range::NonNegative());
  p.kd = spec.Joint("kd", p.kd, Range::NonNegative());
  p.output = spec.String("output", "torque", {"torque", "acceleration"}) == "acceleration"
                 ? PidParams::Output::kAcceleration
                 : PidParams::Output::kTorque;
  p.integral_limit = spec.OptionalJoint("integral_limit", Range::Positive());
  auto nominal = NominalModel(spec, context);
  p.Validate(spec.Location());
  return std::make_unique<Pid>(p, std::move(nominal));
}

std::unique_ptr<Controller> MakeFosmc(ConfigNode& spec, const ControllerContext& context) {
  FosmcParams p;
  p.alpha = spec.Joint("alpha", p.alpha, Range::NonNegative());
  p.beta = spec.Joint("beta", p.beta, Range::NonNegative());
  p.kr = spec.Joint("kr", p.kr, Range::Positive());
  p.mu = spec.Number("mu", p.mu, Range::Open(0, 1));
  p.variant = spec.String("variant", "corrected", {"corrected", "paper"}) == "paper"
                  ? FosmcParams::Variant::kPaper
                  : FosmcParams::Variant::kCorrected;
  ReadFractional(spec, p, context);
  auto nominal = NominalModel(spec, context);
  p.Validate(spec.Location());
  return std::make_unique<Fosmc>(p, std::move(nominal), context.control_period);
}

}  // namespace

std::vector<std::string> ControllerTypes() { return {"pid", "fosmc", "none"}; }

std::unique_ptr<Controller> MakeController(ConfigNode& spec, const ControllerContext& context) {
  KOOPCTL_DEMAND(context.plant != nullptr);
  const std::string type = spec.String("type", std::nullopt, ControllerTypes());
  std::unique_ptr<Controller> controller;
  if (type == "pid") {
    controller = MakePid(spec, context);
  } else if (type == "fosmc") {
    controller = MakeFosmc(spec, context);
  } else {
    controller = std::make_unique<ZeroTorque>();
  }
  spec.Finish();
  return controller;
}

}  // namespace koopctl::control
