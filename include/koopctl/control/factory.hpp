#pragma once
// The one factory that builds every controller from its problem-file block. Types (contract):
//   "pid"    kp, ki, kd (one number, or one per joint), output "torque"|"acceleration", integral_limit, model
//   "fosmc"  alpha, beta, kr (one number, or one per joint), mu, variant "corrected"|"shortcut"|"paper"
//            (fractional_surface.hpp),
//            fractional {method "exact"|"fast" (default "fast"), tolerance, form}, model
//   "kfosmc" the fosmc keys, mode "arm"|"model_space", regularization, torque_limit (default: none,
//            the plant's limit clips the command), and model: a model file
//            (JSON, path relative to the problem) or an inline recipe {"collect": {...},
//            "identify": {...}} that the caller runs first (ControllerContext::build_model)
//   "koopman_mpc" horizon, period, q, q_velocity, r, r_delta, input_bounds (default: ± the plant's torque
//            limit), output_bounds, solver, max_iterations (koopman_mpc.hpp), and model as kfosmc's
//   "none"   zero torque
// `model` is the controller's nominal plant (a plant block); it defaults to the simulated plant,
// so that model mismatch is a one-key change. `form` is "rl", "caputo", or
// {"derivative": ..., "integral": ...} (see fosmc.hpp).

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "koopctl/control/collect_spec.hpp"
#include "koopctl/control/controller.hpp"
#include "koopctl/control/controllers/fosmc.hpp"
#include "koopctl/control/controllers/koopman_mpc.hpp"
#include "koopctl/control/controllers/pid.hpp"
#include "koopctl/core/config.hpp"
#include "koopctl/core/schema.hpp"
#include "koopctl/core/schema_eigen.hpp"
#include "koopctl/koopman/model.hpp"
#include "koopctl/model/manipulator_plant.hpp"
#include "koopctl/model/plant_config.hpp"

namespace koopctl::control {

/// `fractional.form`: one form for both groups ("rl", "caputo") or {"derivative", "integral"}.
struct FormSpec {
  fractional::Form derivative = FosmcParams{}.derivative_form;
  fractional::Form integral = FosmcParams{}.integral_form;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("derivative", &derivative, "form of the α (derivative) group"));
    a->Visit(schema::Nvp("integral", &integral, "form of the β (integral) group"));
  }
  static void ReadFrom(ConfigNode& node, const std::string& key, FormSpec* value);
  static Json ToJson(const FormSpec& value);
  static Json JsonSchema();
};

/// The "fractional" block of fosmc and kfosmc; its defaults are FosmcParams'.
struct FractionalSpec {
  fractional::Method method = FosmcParams{}.fractional.method;
  double tolerance = FosmcParams{}.fractional.tolerance;
  FormSpec form;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("method", &method, "exact (full memory) or fast (near-constant cost per step)"));
    a->Visit(schema::Nvp("tolerance", &tolerance, "fast method: bound on the relative weight error")
                 .In(fractional::OperatorOptions::kToleranceRange));
    a->Visit(schema::Nvp("form", &form, "Riemann–Liouville or Caputo, for both groups or per group"));
  }
  void ApplyTo(FosmcParams* p) const;
  /// Validates the law's parameters with this block applied (FosmcParams::Validate).
  void ValidateWith(const FosmcParams& params, const std::string& where) const;
};

struct PidSpec {
  static constexpr const char* kType = "pid";
  PidParams params;
  std::optional<model::PlantSpec> model;
  template <class Archive>
  void Serialize(Archive* a) {
    params.Serialize(a);
    a->Visit(schema::Nvp("model", &model, "the controller's nominal plant; absent: the simulated one")
                 .TypeOptional());
  }
  void Validate(const std::string& where) const { params.Validate(where); }
};

struct FosmcSpec {
  static constexpr const char* kType = "fosmc";
  FosmcParams params;
  FractionalSpec fractional;
  std::optional<model::PlantSpec> model;
  template <class Archive>
  void Serialize(Archive* a) {
    params.Serialize(a);
    a->Visit(schema::Nvp("fractional", &fractional, "the Grünwald–Letnikov operators"));
    a->Visit(schema::Nvp("model", &model, "the controller's nominal plant; absent: the simulated one")
                 .TypeOptional());
  }
  void Validate(const std::string& where) const;
};

enum class KfosmcMode { kArm, kModelSpace };
inline std::span<const schema::Choice<KfosmcMode>> Choices(KfosmcMode) {
  static constexpr schema::Choice<KfosmcMode> kNames[] = {{KfosmcMode::kArm, "arm"},
                                                          {KfosmcMode::kModelSpace, "model_space"}};
  return kNames;
}

/// kfosmc's `model`: a model file (relative to the problem) or an inline recipe {collect,
/// identify}. Kept as written: the recipe runs when the controller is built (ControllerContext::
/// build_model). It is read as declared all the same, so that a typo in the recipe of a controller
/// that is not run is refused like one in any other block, and the problem schema describes it.
struct ModelSource {
  Json json;
  static void ReadFrom(ConfigNode& node, const std::string& key, ModelSource* value);
  static Json ToJson(const ModelSource& value) { return value.json; }
  static Json JsonSchema();  ///< refers to koopman::DictionarySpec::Definitions() as "#/$defs"
};

struct KfosmcSpec {
  static constexpr const char* kType = "kfosmc";
  FosmcParams params;
  FractionalSpec fractional;
  KfosmcMode mode = KfosmcMode::kArm;
  double regularization = 1e-9;
  std::optional<JointVec> torque_limit;
  ModelSource model;
  template <class Archive>
  void Serialize(Archive* a) {
    params.Serialize(a);
    a->Visit(schema::Nvp("fractional", &fractional, "the Grünwald–Letnikov operators"));
    a->Visit(schema::Nvp("mode", &mode, "drive the arm, or the paper's linear model space (eqs. 34–42)"));
    a->Visit(schema::Nvp("regularization", &regularization, "λ of the regularized input inversion, per trace/2")
                 .In(Range::NonNegative()));
    a->Visit(schema::Nvp("torque_limit", &torque_limit, "clamp of the command per joint [N·m]; null: the plant's")
                 .In(Range::Positive()));
    a->Visit(schema::Nvp("model", &model, "a model file (relative to the problem) or a recipe {collect, identify}")
                 .Required());
  }
  void Validate(const std::string& where) const;
};

/// The file of kfosmc's mode "model_space": the paper's operator K on y = (q1..qN, dq1..dqN).
struct ModelSpaceFile {
  std::string description, method;
  std::vector<std::string> state_names;
  schema::Matrix A;
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(schema::Nvp("description", &description, "where K comes from (for the record)"));
    a->Visit(schema::Nvp("method", &method, "how K was obtained (for the record)"));
    a->Visit(schema::Nvp("state_names", &state_names, "the states y, in order (for the record)"));
    a->Visit(schema::Nvp("A", &A, "K, 2N x 2N, rows: the continuous-time generator of dy/dt = K y + u").Required());
  }
};

struct KoopmanMpcSpec {
  static constexpr const char* kType = "koopman_mpc";
  KoopmanMpcParams params;
  ModelSource model;
  template <class Archive>
  void Serialize(Archive* a) {
    params.Serialize(a);
    a->Visit(schema::Nvp("model", &model, "a model file (relative to the problem) or a recipe {collect, identify}")
                 .Required());
  }
  void Validate(const std::string& where) const { params.Validate(where); }
};

struct ZeroTorqueSpec {
  static constexpr const char* kType = "none";
  template <class Archive>
  void Serialize(Archive*) {}
};

/// Every controller type: the registry (the block's "type" picks one).
using ControllerSpec = std::variant<PidSpec, FosmcSpec, KfosmcSpec, KoopmanMpcSpec, ZeroTorqueSpec>;

struct ControllerContext {
  std::shared_ptr<const model::ManipulatorPlant> plant;  ///< the simulated plant
  double control_period = 1e-4;
  double t_final = 20;
  std::filesystem::path base_dir;  ///< relative file paths in the block are resolved here
  /// Runs an inline model recipe (node = the kfosmc or koopman_mpc block's `model`); null: recipes are refused.
  /// The model is identified on `plant` (the simulated, true plant).
  std::function<std::shared_ptr<const koopman::KoopmanModel>(ConfigNode& recipe,
                                                             const model::ManipulatorPlant& plant)>
      build_model;
};

/// Every registered type, for messages and the contract test.
std::vector<std::string> ControllerTypes();

/// Reads and finishes a controller block. Throws InputError naming the key.
ControllerSpec ReadController(ConfigNode& block);
/// Builds a controller read from `block` (named in messages; a model file or recipe is read
/// here). Throws InputError naming the key.
std::unique_ptr<Controller> BuildController(const ControllerSpec& spec, ConfigNode& block,
                                            const ControllerContext& context);
/// ReadController, then BuildController.
std::unique_ptr<Controller> MakeController(ConfigNode& block, const ControllerContext& context);

}  // namespace koopctl::control
