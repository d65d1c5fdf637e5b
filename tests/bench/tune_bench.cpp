// What one tuning evaluation costs (tune::TuningProblem::Evaluate), per controller, at 1 and 2
// threads, and how much of it lies outside sim::Simulate. The task is built outside the timing,
// as the tuner builds it once. Counter `evals_per_s` is evaluations per wall second.
//
//   BM_Evaluate/<problem>/<controller>/threads:N  one evaluation: every scenario, cost, constraints
//   BM_Simulate/<problem>/<controller>            sim::Simulate alone on the nominal problem, with
//                                                 the metrics observer the evaluator uses
// For a one-scenario problem, (Evaluate - Simulate) / Evaluate is the evaluator's overhead.

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <string>

#include "koopctl/app/tune.hpp"
#include "koopctl/io/problem.hpp"
#include "koopctl/report/metrics.hpp"
#include "koopctl/sim/simulation.hpp"
#include "koopctl/tune/evaluator.hpp"

namespace {

using namespace koopctl;

std::string ProblemPath(const std::string& name) { return std::string(KOOPCTL_SOURCE_DIR) + "/problems/" + name + ".json"; }

void Evaluate(benchmark::State& state, const std::string& problem, const std::string& controller) {
  const tbb::global_control pool(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(state.range(0)));
  const tune::TuningProblem t =
      tune::TuningProblem::Load({ProblemPath(problem), controller, std::nullopt, std::nullopt, {}}, app::RunModelRecipe);
  for (auto _ : state) benchmark::DoNotOptimize(t.Evaluate(t.initial()).cost);
  state.counters["evals_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["scenarios"] = static_cast<double>(t.scenarios().size());
}

void Simulate(benchmark::State& state, const std::string& problem, const std::string& controller) {
  io::LoadOptions load;
  load.only = {controller};
  load.build_model = [](ConfigNode& recipe, const model::ManipulatorPlant& plant, const sim::SimOptions& integration) {
    return std::make_shared<const koopman::KoopmanModel>(
        koopman::KoopmanModel::FromJson(app::RunModelRecipe(recipe, plant, integration), "recipe"));
  };
  // tuning.set applies for tuning only; the nominal problem under it is what Evaluate runs.
  const Json file = ReadJsonFile(ProblemPath(problem));
  std::vector<std::string> set;
  for (const auto& o : file["tuning"][controller]["set"]) set.push_back(o.get<std::string>());
  io::Problem p = io::LoadProblem(ProblemPath(problem), set, load);
  auto& c = *p.controllers.front().controller;
  for (auto _ : state) {
    report::MetricsAccumulator metrics(p.error_times);
    const sim::SimResult r =
        sim::Simulate(*p.plant, c, *p.reference, *p.disturbance, p.initial_state, p.simulation, {metrics.AsObserver()});
    benchmark::DoNotOptimize(metrics.Result().ise.data());
    benchmark::DoNotOptimize(r.t_end);
  }
}

// Paper-length evaluations take 0.05-3 s: a few iterations are enough for a stable median.
#define KOOPCTL_EVAL(problem, controller)                                                      \
  BENCHMARK_CAPTURE(Evaluate, problem/controller, #problem, #controller)                       \
      ->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0)

KOOPCTL_EVAL(paper_2dof, pid);
KOOPCTL_EVAL(paper_2dof, fosmc);
KOOPCTL_EVAL(paper_2dof, kfosmc);
KOOPCTL_EVAL(tune_robust, pid);
KOOPCTL_EVAL(tune_robust, fosmc);
BENCHMARK_CAPTURE(Simulate, paper_2dof/pid, "paper_2dof", "pid")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK_CAPTURE(Simulate, paper_2dof/fosmc, "paper_2dof", "fosmc")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);
BENCHMARK_CAPTURE(Simulate, paper_2dof/kfosmc, "paper_2dof", "kfosmc")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

}  // namespace
