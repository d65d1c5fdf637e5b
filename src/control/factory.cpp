#include "koopctl/control/factory.hpp"

#include <cmath>

#include "koopctl/control/controllers/fosmc.hpp"
#include "koopctl/control/controllers/kfosmc.hpp"
#include "koopctl/control/controllers/koopman_mpc.hpp"
#include "koopctl/control/controllers/pid.hpp"
#include "koopctl/control/controllers/zero_torque.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/model/plant_config.hpp"

namespace koopctl::control {

void FormSpec::ReadFrom(ConfigNode& node, const std::string& key, FormSpec* value) {
  const Json* raw = node.Optional(key);
  if (!raw) return;
  if (raw->is_object()) {
    ConfigNode form = node.Child(key);
    schema::Read(form, value);
    return;
  }
  value->derivative = value->integral = schema::ParseEnum<fractional::Form>(
      node.String(key, std::nullopt, schema::Names<fractional::Form>()), node.Where(key));
}

Json FormSpec::ToJson(const FormSpec& value) {
  if (value.derivative == value.integral) return schema::ToName(value.derivative);
  return schema::Write(value);
}

Json FormSpec::JsonSchema() {
  return {{"oneOf", Json::array({Json{{"type", "string"}, {"enum", schema::Names<fractional::Form>()}},
                                 schema::ObjectSchema<FormSpec>()})}};
}

void FractionalSpec::ApplyTo(FosmcParams* p) const {
  p->fractional.method = method;
  p->fractional.tolerance = tolerance;
  p->derivative_form = form.derivative;
  p->integral_form = form.integral;
}

void FractionalSpec::ValidateWith(const FosmcParams& params, const std::string& where) const {
  FosmcParams p = params;
  ApplyTo(&p);
  p.Validate(where);
}

void FosmcSpec::Validate(const std::string& where) const { fractional.ValidateWith(params, where); }

void ModelSource::ReadFrom(ConfigNode& node, const std::string& key, ModelSource* value) {
  const Json& raw = node.Raw(key);  // required
  if (raw.is_object()) {
    ConfigNode recipe = node.Child(key);
    ConfigNode collect = recipe.Child("collect");
    schema::Read<CollectSpec>(collect);
    // As the recipe's runners read it (app::SimulateInto, app::RunModelRecipe): the same messages.
    ConfigNode identify = recipe.Child("identify");
    koopman::IdentifyConfig::FromJson(identify.json(), identify.Location());
    recipe.Finish();
  } else {
    KOOPCTL_THROW_UNLESS(raw.is_string(), node.Where(key) << ": expected a model file path or a recipe "
                                                             "{\"collect\": ..., \"identify\": ...}, got "
                                                          << raw.dump());
  }
  value->json = raw;
}

Json ModelSource::JsonSchema() {
  Json collect = schema::ObjectSchema<CollectSpec>(), identify = schema::ObjectSchema<koopman::IdentifyConfig>();
  collect["description"] = "collected on the simulated plant, with the problem's integrator";
  identify["description"] = "the identification config, as koopctl identify --config reads it";
  const Json recipe = {{"type", "object"},
                       {"required", Json::array({"collect", "identify"})},
                       {"properties", {{"collect", collect}, {"identify", identify}}},
                       {"additionalProperties", false}};
  return {{"oneOf", Json::array({Json{{"type", "string"}, {"description", "a model file, relative to the problem"}},
                                 recipe})}};
}

void KfosmcSpec::Validate(const std::string& where) const { fractional.ValidateWith(params, where); }

namespace {

std::shared_ptr<const model::ManipulatorPlant> NominalModel(const std::optional<model::PlantSpec>& spec,
                                                            ConfigNode& block, const ControllerContext& context) {
  if (!spec) return context.plant;
  std::shared_ptr<const model::ManipulatorPlant> nominal = model::MakePlant(*spec, context.base_dir);
  KOOPCTL_THROW_UNLESS(nominal->num_joints() == context.plant->num_joints(),
                       block.Where("model") << ": the nominal plant " << nominal->description() << " has "
                                            << nominal->num_joints() << " joints; the simulated "
                                            << context.plant->description() << " has "
                                            << context.plant->num_joints());
  return nominal;
}

/// The law's parameters with the fractional block applied and the operators sized for the run.
FosmcParams LawParams(const FosmcParams& params, const FractionalSpec& fractional,
                      const ControllerContext& context) {
  FosmcParams p = params;
  fractional.ApplyTo(&p);
  p.fractional.max_samples = static_cast<long>(std::ceil(context.t_final / context.control_period)) + 1;
  return p;
}

std::unique_ptr<Controller> Build(const PidSpec& spec, ConfigNode& block, const ControllerContext& context) {
  return std::make_unique<Pid>(spec.params, NominalModel(spec.model, block, context));
}

std::unique_ptr<Controller> Build(const FosmcSpec& spec, ConfigNode& block, const ControllerContext& context) {
  const FosmcParams p = LawParams(spec.params, spec.fractional, context);
  p.Validate(block.Location());
  return std::make_unique<Fosmc>(p, NominalModel(spec.model, block, context), context.control_period);
}

/// The paper's K, used as it is printed: a continuous-time generator on the lifted state (q, q̇).
model::LinearPlant ReadModelSpaceOperator(const Json& json, const std::string& source, int joints) {
  ConfigNode node(json, source, "");
  ModelSpaceFile file;
  schema::Read(node, &file);
  KOOPCTL_THROW_UNLESS(file.A.value.rows() == 2 * joints && file.A.value.cols() == 2 * joints,
                       source << ": A: expected the " << 2 * joints << " x " << 2 * joints
                              << " operator K of the model space, got " << file.A.value.rows() << " x "
                              << file.A.value.cols());
  return model::LinearPlant(file.A.value, source + ": A");
}

/// An arm model from a `model` source (kfosmc mode "arm", koopman_mpc): the inline recipe run by
/// the caller, identified once, or the model file.
std::shared_ptr<const koopman::KoopmanModel> ArmModel(const ModelSource& source, ConfigNode& block,
                                                      const ControllerContext& context) {
  if (source.json.is_object()) {
    KOOPCTL_THROW_UNLESS(context.build_model != nullptr,
                         block.Where("model") << ": an inline model recipe runs only under `koopctl simulate`");
    ConfigNode recipe(source.json, block.source(), schema::ChildPath(block, "model"));
    return context.build_model(recipe, *context.plant);
  }
  // Not an object: a string (ModelSource::ReadFrom).
  const std::filesystem::path path = context.base_dir / source.json.get<std::string>();
  return std::make_shared<const koopman::KoopmanModel>(koopman::KoopmanModel::FromJson(ReadJsonFile(path), path.string()));
}

std::unique_ptr<Controller> Build(const KfosmcSpec& spec, ConfigNode& block, const ControllerContext& context) {
  const FosmcParams p = LawParams(spec.params, spec.fractional, context);
  p.Validate(block.Location());
  if (spec.mode == KfosmcMode::kModelSpace) {
    KOOPCTL_THROW_UNLESS(!spec.model.json.is_object(), block.Where("model")
                                                           << ": an inline recipe builds an arm model; "
                                                              "mode \"model_space\" takes a model file");
    const std::filesystem::path path = context.base_dir / spec.model.json.get<std::string>();
    return std::make_unique<ModelSpaceKfosmc>(
        p, ReadModelSpaceOperator(ReadJsonFile(path), path.string(), context.plant->num_joints()),
        context.control_period);
  }
  return std::make_unique<Kfosmc>(p, ArmModel(spec.model, block, context), context.control_period,
                                  spec.regularization, spec.torque_limit, block.Location());
}

std::unique_ptr<Controller> Build(const KoopmanMpcSpec& spec, ConfigNode& block, const ControllerContext& context) {
  KoopmanMpcParams p = spec.params;
  // Without input_bounds, the plant's torque limit: the MPC then never asks for more than the arm takes.
  if (!p.input_bounds && context.plant->torque_limit()) {
    p.input_bounds = MpcBounds{-*context.plant->torque_limit(), *context.plant->torque_limit()};
  }
  return std::make_unique<KoopmanMpc>(p, ArmModel(spec.model, block, context), context.control_period,
                                      context.t_final, block.Location());
}

std::unique_ptr<Controller> Build(const ZeroTorqueSpec&, ConfigNode&, const ControllerContext& context) {
  return std::make_unique<ZeroTorque>(context.plant->num_joints());
}

}  // namespace

std::vector<std::string> ControllerTypes() { return schema::internal::TypeNames<ControllerSpec>(); }

ControllerSpec ReadController(ConfigNode& block) {
  ControllerSpec spec;
  schema::ReadPolymorphic(block, &spec);
  return spec;
}

std::unique_ptr<Controller> BuildController(const ControllerSpec& spec, ConfigNode& block,
                                            const ControllerContext& context) {
  KOOPCTL_DEMAND(context.plant != nullptr);
  // Per-joint keys were read as one value or N: size them to the plant before anything is built.
  ControllerSpec sized = spec;
  schema::ResolveJointFields(&sized, context.plant->num_joints(), block.Location(), context.plant->description());
  return std::visit([&](const auto& s) { return Build(s, block, context); }, sized);
}

std::unique_ptr<Controller> MakeController(ConfigNode& block, const ControllerContext& context) {
  return BuildController(ReadController(block), block, context);
}

}  // namespace koopctl::control
