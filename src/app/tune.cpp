#include "koopctl/app/tune.hpp"

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include "koopctl/app/collect.hpp"
#include "koopctl/app/commands.hpp"
#include "koopctl/app/identify.hpp"
#include "koopctl/core/dist.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/io/output.hpp"
#include "koopctl/io/problem.hpp"
#include "koopctl/koopman/identify.hpp"
#include "koopctl/tune/evaluator.hpp"
#include "koopctl/version.hpp"
#include "guard.hpp"

namespace koopctl::app {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

// Relative file paths in the problem (reference.file, controllers.*.model) resolve against the
// problem's folder; re-base them so that the same files resolve from `to`.
void RebasePaths(Json& problem, const std::filesystem::path& from, const std::filesystem::path& to) {
  const auto rebase = [&](Json& value) {
    if (!value.is_string()) return;
    const std::filesystem::path file = value.get<std::string>();
    if (file.is_absolute()) return;
    const auto target = std::filesystem::absolute(from / file).lexically_normal();
    const auto relative = target.lexically_relative(std::filesystem::absolute(to).lexically_normal());
    value = (relative.empty() ? target : relative).generic_string();
  };
  if (problem.contains("reference") && problem["reference"].is_object() && problem["reference"].contains("file")) {
    rebase(problem["reference"]["file"]);
  }
  if (problem.contains("controllers") && problem["controllers"].is_object()) {
    for (auto& item : problem["controllers"].items()) {
      Json& spec = item.value();
      if (spec.is_object() && spec.contains("model")) rebase(spec["model"]);
    }
  }
}

}  // namespace

Json RunModelRecipe(ConfigNode& recipe, const model::ManipulatorPlant& plant, const sim::SimOptions& integration) {
  ConfigNode collect = recipe.Child("collect");
  CollectedData data = CollectData(plant, collect, integration);
  ConfigNode identify = recipe.Child("identify");
  const auto config = koopman::IdentifyConfig::FromJson(identify.json(), identify.Location());
  recipe.Finish();
  return ModelReport(koopman::Identify(data.data, config));
}

namespace {

Json ScenarioTerms(const tune::TuningProblem& t, const tune::TuningProblem::Evaluation& e) {
  const auto pair = [](const JointVec& v) {
    Json out = Json::array();
    for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
    return out;
  };
  Json out = Json::array();
  for (size_t s = 0; s < e.scenarios.size(); ++s) {
    Json terms = e.scenarios[s].ToJson();
    terms["name"] = t.scenarios()[s].name;
    terms["weight"] = t.scenarios()[s].weight;
    terms["weighted_cost"] = t.scenarios()[s].weight * e.scenarios[s].cost;
    const report::Metrics& m = e.metrics[s];
    terms["max_abs_torque"] = pair(m.max_abs_torque);
    terms["max_abs_commanded_torque"] = pair(m.max_abs_commanded_torque);
    terms["saturation_time"] = pair(m.saturation_time);
    Json values = Json::object();
    for (size_t i = 0; i < t.options().constraints.size(); ++i) {
      values[t.options().constraints[i].Label()] = e.values[s][i];
    }
    terms["constraint_values"] = values;
    out.push_back(std::move(terms));
  }
  return out;
}

Json Constraints(const tune::TuningProblem& t, const tune::TuningProblem::Evaluation& initial,
                 const tune::TuningProblem::Evaluation& best) {
  Json out = Json::array();
  for (size_t i = 0; i < t.options().constraints.size(); ++i) {
    const tune::Constraint& c = t.options().constraints[i];
    Json j = c.ToJson();
    j["initial"] = initial.g[i] + c.max;  // the worst scenario's value
    j["best"] = best.g[i] + c.max;
    j["g_initial"] = initial.g[i];
    j["g_best"] = best.g[i];
    j["satisfied"] = best.g[i] <= 0;
    out.push_back(std::move(j));
  }
  return out;
}

// One line on a terminal, rewritten in place: evaluation k of the budget, best cost, feasible,
// elapsed, ETA.
tune::Progress ProgressLine(bool show, Clock::time_point start) {
  if (!show) return nullptr;
  return [start](long done, long budget, double best, bool feasible) {
    const double elapsed = Seconds(start);
    const double eta = done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(std::max(0L, budget - done)) : 0;
    std::fprintf(stderr, "\rtune: evaluation %ld/%ld  best %.6g (%s)  elapsed %.0f s  ETA %.0f s   ", done, budget,
                 best, feasible ? "feasible" : "infeasible", elapsed, eta);
    std::fflush(stderr);
  };
}

Json Outline(const TuneArgs& args, const tune::TuningProblem& t, const tune::TuneSummary& summary) {
  Json result;
  result["koopctl_version"] = kVersion;
  result["command"] = "tune";
  result["problem"] = args.problem.generic_string();
  result["controller"] = t.controller();
  result["overrides"] = args.overrides;
  const Json settings = t.options().ToJson();  // held: items() of a temporary would dangle
  for (const auto& item : settings.items()) result[item.key()] = item.value();
  result["cost"] = t.cost().ToJson();
  result["scenarios"] = Json::array();
  for (const auto& s : t.scenarios()) result["scenarios"].push_back(s.ToJson());
  result["scenario_sample"] = t.scenario_set().sample.count > 0 ? t.scenario_set().sample.ToJson() : Json(nullptr);
  Json parameters = Json::array();
  for (size_t i = 0; i < t.options().parameters.size(); ++i) {
    const tune::Parameter& p = t.options().parameters[i];
    parameters.push_back({{"key", p.key},
                          {"joint", p.joint ? Json(*p.joint) : Json(nullptr)},
                          {"label", p.Label()},
                          {"lower", p.lower},
                          {"upper", p.upper},
                          {"log", p.log},
                          {"initial", summary.initial_values[i]},
                          {"best", summary.best_values[i]}});
  }
  result["parameters"] = parameters;
  result["status"] = summary.status;
  result["nlopt_status"] = summary.nlopt_status;
  result["message"] = summary.message;
  result["evaluations"] = summary.evaluations;
  result["identifications"] = t.identifications();
  return result;
}

}  // namespace

// Under MPI (several ranks) every rank loads the problem (and runs a model recipe) and takes
// part in every evaluation, which splits the scenarios over the ranks (TuningProblem::
// EvaluatePoint); NLopt runs the same searches on every rank, one after another, since each
// evaluation is a collective. The report's two re-evaluations are split too (EvaluateOnRoot);
// rank 0 alone then runs the tuned trajectory and builds the outputs, the other ranks return an
// empty output. A failure on any rank before then is every rank's (dist::Failure).
TuneOutput RunTuning(const TuneArgs& args) {
  const bool distributed = dist::Size() > 1;
  const Clock::time_point start = Clock::now();
  const int threads = args.threads.value_or(tbb::info::default_concurrency());
  std::optional<tbb::global_control> pool;
  std::optional<tune::TuningProblem> loaded;
  dist::Checked([&] {
    internal::GuardTune(args);  // without an output folder (the Python module), nothing to guard
    KOOPCTL_THROW_UNLESS(threads >= 1, "--threads: expected >= 1, got " << threads);
    pool.emplace(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
    loaded.emplace(tune::TuningProblem::Load({args.problem, args.controller, args.budget, args.seed, args.overrides},
                                             RunModelRecipe));
  });
  const tune::TuningProblem& t = *loaded;
  const double setup_seconds = Seconds(start);
  const bool show = !args.quiet && isatty(fileno(stderr)) && dist::IsRoot();
  const Clock::time_point tuning_start = Clock::now();
  tune::TuneSummary summary;
  dist::Checked([&] {
    summary = tune::Minimize(
        t.options(), t.initial(), [&](const std::vector<double>& v) { return t.EvaluatePoint(v); },
        ProgressLine(show, tuning_start), distributed);
    if (show) std::fprintf(stderr, "\n");
    if (!summary.usable) throw RunError(t.options().location + ": " + summary.BriefReport());
  });
  const double tuning_seconds = Seconds(tuning_start);
  // Re-evaluated for their cost terms (split over the ranks too, whole on rank 0); the simulation
  // is deterministic, so they must agree.
  const tune::TuningProblem::Evaluation initial = t.EvaluateOnRoot(summary.initial_values);
  const tune::TuningProblem::Evaluation best = t.EvaluateOnRoot(summary.best_values);
  if (!dist::IsRoot()) return {};
  KOOPCTL_DEMAND(initial.cost == summary.initial_cost && best.cost == summary.best_cost);

  const std::string trajectory = t.controller() + ".csv";
  const std::string model_file = t.controller() + "_model.json";
  Json result = Outline(args, t, summary);
  result["feasible"] = summary.best_feasible;
  result["constraints"] = Constraints(t, initial, best);
  result["initial"] = {{"cost", summary.initial_cost}, {"values", summary.initial_values},
                       {"feasible", summary.initial_feasible}, {"scenarios", ScenarioTerms(t, initial)}};
  result["best"] = {{"cost", summary.best_cost}, {"values", summary.best_values},
                    {"feasible", summary.best_feasible}, {"scenarios", ScenarioTerms(t, best)}};
  result["cost_ratio"] = summary.best_cost > 0 ? Json(summary.initial_cost / summary.best_cost) : Json(nullptr);
  const Json summary_json = summary.ToJson();
  result["stages"] = summary_json["stages"];
  result["history"] = summary_json["history"];
  result["outputs"] = {{"tuned_problem", "tuned_problem.json"}, {"report", "report.json"}, {"trajectory", trajectory}};
  if (!t.model_json().is_null()) result["outputs"]["model"] = model_file;
  result["reproduce"] = "koopctl simulate tuned_problem.json --controllers " + t.controller();

  // The tuned problem, nominal (no scenario overrides), as `simulate` would run it.
  Json tuned = t.WithValues(summary.best_values);
  io::LoadOptions load;
  load.only = {t.controller()};
  load.build_model = [&](ConfigNode&, const model::ManipulatorPlant&, const sim::SimOptions&) {
    return std::make_shared<const koopman::KoopmanModel>(koopman::KoopmanModel::FromJson(t.model_json(), model_file));
  };
  io::Problem problem = io::LoadProblemJson(tuned, args.problem, load);
  RunOutcome run = RunController(problem, problem.controllers.front());
  RebasePaths(tuned, args.problem.parent_path(), args.out);
  if (!t.model_json().is_null()) tuned["controllers"][t.controller()]["model"] = model_file;  // beside it in DIR
  Json report;
  report["koopctl_version"] = kVersion;
  report["command"] = "tune";
  report["problem"] = tuned;
  if (const auto warnings = problem.plant->warnings(); !warnings.empty()) report["warnings"] = result["warnings"] = warnings;
  report["runs"] = Json::array({run.summary});
  // Wall times live apart from the results: everything else is the same for every thread count.
  result["timing"] = {{"threads", threads}, {"setup_seconds", setup_seconds}, {"tuning_seconds", tuning_seconds},
                      {"wall_seconds", Seconds(start)},
                      {"evaluations_per_second", static_cast<double>(summary.evaluations) / tuning_seconds}};

  io::OutputSet out;
  out.AddJson(args.out / "tuned_problem.json", tuned);
  out.AddJson(args.out / "report.json", report);
  if (!t.model_json().is_null()) out.AddJson(args.out / model_file, t.model_json());
  out.Add(args.out / trajectory, std::move(run.trajectory));
  out.AddJson(args.out / "tune.json", result);  // last: the set's mark (io::OutputSet)
  return {std::move(result), std::move(tuned), std::move(out)};
}

Json Tune(const TuneArgs& args) {
  TuneOutput output = RunTuning(args);
  if (dist::IsRoot()) output.files.Commit();
  return std::move(output.result);
}

}  // namespace koopctl::app
