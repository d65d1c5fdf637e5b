#include <cmath>

#include "koopctl/app/commands.hpp"
#include "koopctl/io/output.hpp"
#include "koopctl/io/trajectory.hpp"
#include "koopctl/report/metrics.hpp"
#include "koopctl/version.hpp"

namespace koopctl::app {

RunOutcome RunController(const io::Problem& problem, io::NamedController& named) {
  auto& controller = *named.controller;
  const auto& sim = problem.simulation;
  const long stride =
      std::max(1L, static_cast<long>(std::llround(problem.record_period / sim.control_period)));
  io::TrajectoryRecorder recorder(controller.SignalNames(), stride);
  report::MetricsAccumulator metrics(problem.error_times);
  const sim::SimResult result =
      sim::Simulate(*problem.plant, controller, *problem.reference, *problem.disturbance,
                    problem.initial_state, sim, {metrics.AsObserver(), recorder.AsObserver()});
  Json run;
  run["name"] = named.name;
  run["type"] = controller.type();
  run["status"] = sim::ToString(result.status);
  run["t_end"] = result.t_end;
  if (!result.message.empty()) run["message"] = result.message;
  run["samples"] = result.samples;
  run["integrator_steps"] = result.integrator_steps;
  run["metrics"] = metrics.Result().ToJson();
  run["trajectory"] = named.name + ".csv";
  return {run, recorder.ToCsv()};
}

Json Simulate(const SimulateArgs& args) {
  io::Problem problem = io::LoadProblem(args.problem, args.overrides, args.controllers);
  Json report;
  report["koopctl_version"] = kVersion;
  report["command"] = "simulate";
  report["problem"] = problem.json;
  report["runs"] = Json::array();
  io::OutputSet out;
  for (auto& named : problem.controllers) {
    RunOutcome outcome = RunController(problem, named);
    out.Add(args.out / (named.name + ".csv"), std::move(outcome.trajectory));
    report["runs"].push_back(std::move(outcome.summary));
  }
  out.AddJson(args.out / "report.json", report);
  out.Commit();
  return report;
}

}  // namespace koopctl::app
