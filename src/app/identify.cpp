#include "koopctl/app/identify.hpp"

#include "koopctl/io/output.hpp"
#include "koopctl/io/trajectory.hpp"
#include "koopctl/koopman/validate.hpp"
#include "koopctl/version.hpp"

namespace koopctl::app {

std::vector<std::string> StateColumns(const koopman::IdentifyConfig& config) {
  return config.state.value_or(std::vector<std::string>{"q1", "q2", "dq1", "dq2"});
}

std::vector<std::string> InputColumns(const koopman::IdentifyConfig& config) {
  if (config.input) return *config.input;
  if (config.method == koopman::Method::kEdmd) return {};
  return {"tau1", "tau2"};
}

Json ModelReport(const koopman::IdentifyResult& result) {
  Json model = result.model.ToJson();
  Json& fit = model["fit"];
  fit["status"] = result.status == koopman::IdentifyStatus::kConverged ? "converged" : "no_convergence";
  fit["message"] = result.message;
  fit["snapshots"] = result.snapshots;
  fit["regressors"] = result.regressors;
  fit["residual_rms"] = result.residual_rms;
  fit["rank"] = result.rank;
  return model;
}

Json Identify(const IdentifyArgs& args) {
  std::vector<std::filesystem::path> inputs = args.data;
  inputs.push_back(args.config);
  io::GuardOutputs(inputs, {args.out});
  const Json config_json = ReadJsonFile(args.config);
  const auto config = koopman::IdentifyConfig::FromJson(config_json, args.config.string());
  const koopman::Trajectories data =
      io::ReadTrajectories(args.data, StateColumns(config), InputColumns(config));
  const koopman::IdentifyResult result = koopman::Identify(data, config);
  Json model = ModelReport(result);
  // Provenance lives under "fit": the model loader accepts only the model's own keys elsewhere.
  Json files = Json::array();
  for (const auto& d : args.data) files.push_back(d.string());
  model["fit"]["data"] = files;
  model["fit"]["config"] = config.ToJson();
  model["fit"]["koopctl_version"] = kVersion;
  io::OutputSet out;
  out.AddJson(args.out, model);
  out.Commit();
  return model;
}

Json Validate(const ValidateArgs& args) {
  std::vector<std::filesystem::path> inputs = args.data;
  inputs.push_back(args.model);
  io::GuardOutputs(inputs, {args.out});
  const Json model_json = ReadJsonFile(args.model);
  const auto model = koopman::KoopmanModel::FromJson(model_json, args.model.string());
  const koopman::Trajectories data =
      io::ReadTrajectories(args.data, model.state_names(), model.input_names());
  const koopman::ValidationResult result = koopman::Validate(model, data, args.horizon);
  Json report = result.ToJson();
  report["koopctl_version"] = kVersion;
  report["command"] = "validate";
  report["model"] = args.model.string();
  Json files = Json::array();
  for (const auto& d : args.data) files.push_back(d.string());
  report["data"] = files;
  io::OutputSet out;
  out.AddJson(args.out, report);
  out.Commit();
  return report;
}

}  // namespace koopctl::app
