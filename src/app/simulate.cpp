#include <cmath>
#include <sstream>

#include "koopctl/app/collect.hpp"
#include "koopctl/app/commands.hpp"
#include "koopctl/app/identify.hpp"
#include "koopctl/core/resources.hpp"
#include "koopctl/io/output.hpp"
#include "koopctl/io/trajectory.hpp"
#include "koopctl/report/metrics.hpp"
#include "koopctl/version.hpp"
#include "guard.hpp"

namespace koopctl::app {
namespace {

io::Problem LoadProblemFromJson(const SimulateArgs& args, const io::LoadOptions& load) {
  Json json = args.problem_json;
  for (const auto& assignment : args.overrides) io::ApplyOverride(json, assignment);
  return io::LoadProblemJson(std::move(json), args.problem, load);
}

}  // namespace

namespace {

// Control samples per trajectory row. Clamped before the conversion: record_period /
// control_period may exceed every integer.
long RowStride(const io::Problem& problem) {
  const auto& sim = problem.simulation;
  const double per_row = std::min(problem.record_period / sim.control_period, static_cast<double>(sim.samples() + 1));
  return std::max(1L, static_cast<long>(std::llround(per_row)));
}

// The trajectory CSVs are held in memory until the outputs are committed: refuse a problem whose
// rows would not fit before any run starts. A row is at most about 24 bytes per number (shortest
// round-trip decimals and a comma).
void CheckTrajectoryMemory(const io::Problem& problem) {
  const double rows = static_cast<double>(problem.simulation.samples() / RowStride(problem) + 1);
  double bytes = 0;
  for (const auto& named : problem.controllers) {
    const double columns = 1 + 4.0 * problem.plant->num_joints() + static_cast<double>(named.controller->SignalNames().size());
    bytes += rows * 24.0 * columns;
  }
  std::ostringstream what;
  what << problem.controllers.size() << " trajectories of " << rows << " rows";
  CheckMemory(bytes, problem.source + ": simulation.record_period", what.str());
}

}  // namespace

RunOutcome RunController(const io::Problem& problem, io::NamedController& named) {
  auto& controller = *named.controller;
  const auto& sim = problem.simulation;
  const long stride = RowStride(problem);
  io::TrajectoryRecorder recorder(problem.plant->num_joints(), controller.SignalNames(), stride);
  report::MetricsAccumulator metrics(problem.error_times);
  const std::vector<sim::Observer> observers{metrics.AsObserver(), recorder.AsObserver()};
  const sim::SimResult result = sim::Simulate(*problem.plant, controller, *problem.reference,
                                              *problem.disturbance, problem.initial_state, sim, observers);
  Json run;
  run["name"] = named.name;
  run["type"] = controller.type();
  run["acts_on"] = controller.LinearModel() ? "model" : "arm";
  if (const std::string note = controller.Note(); !note.empty()) run["note"] = note;
  run["status"] = sim::ToString(result.status);
  run["t_end"] = result.t_end;
  if (!result.message.empty()) run["message"] = result.message;
  run["samples"] = result.samples;
  run["integrator_steps"] = result.integrator_steps;
  run["metrics"] = metrics.Result().ToJson();
  // Solver statistics (koopman_mpc); wall times only under its `timing` key.
  if (Json extra = controller.RunReport(); !extra.is_null()) run["controller"] = std::move(extra);
  run["trajectory"] = named.name + ".csv";
  return {run, recorder.ToCsv()};
}

SimulateOutput RunSimulation(const SimulateArgs& args) {
  internal::GuardSimulate(args);  // without an output folder (the Python module), names only
  SimulateOutput output;
  output.report = SimulateInto(args, output.files);
  return output;
}

Json SimulateInto(const SimulateArgs& args, io::OutputSet& out) {
  // Inline KFOSMC recipes: collect on the simulated plant, identify, and keep both beside the report.
  Json recipes = Json::object();
  io::LoadOptions load;
  load.only = args.controllers;
  load.build_model = [&](ConfigNode& recipe, const model::ManipulatorPlant& plant,
                         const sim::SimOptions& integration) {
    const std::string controller = recipe.path().substr(std::string("controllers.").size(),
                                                        recipe.path().rfind('.') - std::string("controllers.").size());
    ConfigNode collect = recipe.Child("collect");
    CollectedData data = CollectData(plant, collect, integration);
    ConfigNode identify = recipe.Child("identify");
    const auto config = koopman::IdentifyConfig::FromJson(identify.json(), identify.Location());
    recipe.Finish();
    const koopman::IdentifyResult result = koopman::Identify(data.data, config);
    out.AddJson(SidecarPath(args.out / (controller + "_data.csv")),
                Provenance(data, "koopctl simulate " + args.problem.string() + " (inline recipe of " + controller + ")",
                           args.problem.string()));
    out.Add(args.out / (controller + "_data.csv"), std::move(data.csv));
    out.AddJson(args.out / (controller + "_model.json"), ModelReport(result));
    recipes[controller] = {{"model", controller + "_model.json"}, {"data", controller + "_data.csv"},
                           {"collect", data.summary}};
    return std::make_shared<const koopman::KoopmanModel>(result.model);
  };
  io::Problem problem = args.problem_json.is_null() ? io::LoadProblem(args.problem, args.overrides, load)
                                                    : LoadProblemFromJson(args, load);
  if (!args.out.empty()) io::GuardOutputs(io::ProblemFiles(problem), {args.out});
  CheckTrajectoryMemory(problem);
  Json report;
  report["koopctl_version"] = kVersion;
  report["command"] = "simulate";
  report["problem"] = problem.json;
  if (const auto warnings = problem.plant->warnings(); !warnings.empty()) report["warnings"] = warnings;
  report["runs"] = Json::array();
  for (auto& named : problem.controllers) {
    RunOutcome outcome = RunController(problem, named);
    if (recipes.contains(named.name)) outcome.summary["identified"] = recipes[named.name];
    out.Add(args.out / (named.name + ".csv"), std::move(outcome.trajectory));
    report["runs"].push_back(std::move(outcome.summary));
  }
  out.AddJson(args.out / "report.json", report);
  return report;
}

Json Simulate(const SimulateArgs& args) {
  SimulateOutput output = RunSimulation(args);
  output.files.Commit();
  return std::move(output.report);
}

}  // namespace koopctl::app
