#include "koopctl/control/factory.hpp"

#include <cmath>

#include "koopctl/control/controllers/fosmc.hpp"
#include "koopctl/control/controllers/kfosmc.hpp"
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
  return fractional::ParseForm(node.String(key, std::nullopt, {"rl", "riemann_liouville", "caputo"}),
                               node.Where(key));
}

void ReadFractional(ConfigNode& spec, FosmcParams& p, const ControllerContext& context) {
  p.fractional.max_samples = static_cast<long>(std::ceil(context.t_final / context.control_period)) + 1;
  if (!spec.Optional("fractional")) return;
  ConfigNode f = spec.Child("fractional");
  p.fractional.method =
      fractional::ParseMethod(f.String("method", fractional::ToString(p.fractional.method), {"exact", "fast"}),
                              f.Where("method"));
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

FosmcParams ReadFosmcParams(ConfigNode& spec, const ControllerContext& context) {
  FosmcParams p;
  p.alpha = spec.Joint("alpha", p.alpha, Range::NonNegative());
  p.beta = spec.Joint("beta", p.beta, Range::NonNegative());
  p.kr = spec.Joint("kr", p.kr, Range::Positive());
  p.mu = spec.Number("mu", p.mu, Range::Open(0, 1));
  p.variant = spec.String("variant", "corrected", {"corrected", "paper"}) == "paper"
                  ? FosmcParams::Variant::kPaper
                  : FosmcParams::Variant::kCorrected;
  ReadFractional(spec, p, context);
  p.Validate(spec.Location());
  return p;
}

std::unique_ptr<Controller> MakeFosmc(ConfigNode& spec, const ControllerContext& context) {
  const FosmcParams p = ReadFosmcParams(spec, context);
  return std::make_unique<Fosmc>(p, NominalModel(spec, context), context.control_period);
}

std::unique_ptr<Controller> MakeKfosmc(ConfigNode& spec, const ControllerContext& context) {
  const FosmcParams p = ReadFosmcParams(spec, context);
  const std::string mode = spec.String("mode", "arm", {"arm", "model_space"});
  const double regularization = spec.Number("regularization", 1e-9, Range::NonNegative());
  // Without its own limit KFOSMC leaves clipping to the plant (the same clamp, so the same applied
  // torque): the command it asked for then stays visible as the commanded torque and the time
  // the plant clipped it as saturation_time.
  const std::optional<Vec2> torque_limit = spec.OptionalJoint("torque_limit", Range::Positive());
  const Json& model = spec.Raw("model");
  if (model.is_object()) {
    KOOPCTL_THROW_UNLESS(mode == "arm", spec.Where("model") << ": an inline recipe builds an arm model; "
                                                               "mode \"model_space\" takes a model file");
    KOOPCTL_THROW_UNLESS(context.build_model != nullptr,
                         spec.Where("model") << ": an inline model recipe runs only under `koopctl simulate`");
    ConfigNode recipe = spec.Child("model");
    return std::make_unique<Kfosmc>(p, context.build_model(recipe, *context.plant), context.control_period,
                                    regularization, torque_limit, spec.Location());
  }
  KOOPCTL_THROW_UNLESS(model.is_string(), spec.Where("model") << ": expected a model file path or a recipe "
                                                                 "{\"collect\": ..., \"identify\": ...}, got "
                                                              << model.dump());
  const std::filesystem::path path = context.base_dir / model.get<std::string>();
  const Json json = ReadJsonFile(path);
  if (mode == "model_space") {
    // The paper's K is used as it is printed: a continuous-time generator on the lifted state.
    KOOPCTL_THROW_UNLESS(json.contains("A") && json["A"].is_array() && json["A"].size() == 4,
                         path.string() << ": A: expected the 4 x 4 operator K of the model space");
    Eigen::Matrix4d K;
    for (int r = 0; r < 4; ++r) {
      KOOPCTL_THROW_UNLESS(json["A"][r].is_array() && json["A"][r].size() == 4,
                           path.string() << ": A[" << r << "]: expected 4 numbers");
      for (int c = 0; c < 4; ++c) K(r, c) = json["A"][r][c].get<double>();
    }
    return std::make_unique<ModelSpaceKfosmc>(p, K, context.control_period);
  }
  auto koopman_model =
      std::make_shared<const koopman::KoopmanModel>(koopman::KoopmanModel::FromJson(json, path.string()));
  return std::make_unique<Kfosmc>(p, std::move(koopman_model), context.control_period, regularization,
                                  torque_limit, spec.Location());
}

}  // namespace

std::vector<std::string> ControllerTypes() { return {"pid", "fosmc", "kfosmc", "none"}; }

std::unique_ptr<Controller> MakeController(ConfigNode& spec, const ControllerContext& context) {
  KOOPCTL_DEMAND(context.plant != nullptr);
  const std::string type = spec.String("type", std::nullopt, ControllerTypes());
  std::unique_ptr<Controller> controller;
  if (type == "pid") {
    controller = MakePid(spec, context);
  } else if (type == "fosmc") {
    controller = MakeFosmc(spec, context);
  } else if (type == "kfosmc") {
    controller = MakeKfosmc(spec, context);
  } else {
    controller = std::make_unique<ZeroTorque>();
  }
  spec.Finish();
  return controller;
}

}  // namespace koopctl::control
