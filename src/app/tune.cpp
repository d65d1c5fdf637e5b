#include "koopctl/app/tune.hpp"

#include <cmath>

#include "koopctl/app/commands.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/io/output.hpp"
#include "koopctl/io/problem.hpp"
#include "koopctl/version.hpp"

namespace koopctl::app {
namespace {

// The node at a dotted path, or nullptr.
const Json* Find(const Json& root, const std::string& path) {
  const Json* node = &root;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? dot : dot - start);
    if (!node->is_object() || !node->contains(key)) return nullptr;
    node = &(*node)[key];
    if (dot == std::string::npos) return node;
    start = dot + 1;
  }
}

// The message of a nested InputError without its "koopctl: " prefix, to wrap it in context.
std::string Bare(const InputError& e) {
  const std::string what = e.what();
  const std::string prefix = "koopctl: ";
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

io::Problem Build(Json json, const std::filesystem::path& path, const std::string& controller) {
  io::LoadOptions load;
  load.only = {controller};
  return io::LoadProblemJson(std::move(json), path, load);
}

// The tuning block for `controller`: tuning.<controller>, or tuning itself when it holds
// `parameters` directly.
tune::TuningOptions ReadTuning(const Json& problem, const std::string& source, const std::string& controller) {
  KOOPCTL_THROW_UNLESS(problem.contains("tuning") && problem["tuning"].is_object(),
                       source << ": tuning: missing; expected {\"" << controller << "\": {\"parameters\": [...]}}");
  const Json& tuning = problem["tuning"];
  if (tuning.contains("parameters")) {
    ConfigNode node(tuning, source, "tuning");
    return tune::TuningOptions::FromConfig(node);
  }
  if (!tuning.contains(controller)) {
    std::vector<std::string> names;
    std::string list;
    for (const auto& item : tuning.items()) {
      names.push_back(item.key());
      list += (list.empty() ? "" : ", ") + item.key();
    }
    const std::string near = NearestWord(controller, names);
    KOOPCTL_THROW(source << ": tuning: no block for controller \"" << controller << "\" (blocks: " << list << ")"
                         << (near.empty() ? "" : "; did you mean \"" + near + "\"?"));
  }
  ConfigNode node(tuning[controller], source, "tuning." + controller);
  return tune::TuningOptions::FromConfig(node);
}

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

TuningProblem TuningProblem::Load(const TuneArgs& args) {
  TuningProblem t;
  t.path_ = args.problem;
  t.controller_ = args.controller;
  const std::string source = args.problem.string();
  t.base_ = ReadJsonFile(args.problem);
  for (const auto& o : args.overrides) io::ApplyOverride(t.base_, o);

  const Json* controllers = Find(t.base_, "controllers");
  if (!controllers || !controllers->is_object() || !controllers->contains(args.controller)) {
    std::vector<std::string> names;
    std::string list;
    if (controllers && controllers->is_object()) {
      for (const auto& item : controllers->items()) {
        names.push_back(item.key());
        list += (list.empty() ? "" : ", ") + item.key();
      }
    }
    const std::string near = NearestWord(args.controller, names);
    KOOPCTL_THROW("--controller: no controller \"" << args.controller << "\" in " << source << " (available: " << list
                                                   << ")" << (near.empty() ? "" : "; did you mean \"" + near + "\"?"));
  }
  {
    static const Json kEmpty = Json::object();
    ConfigNode node(t.base_.contains("cost") ? t.base_["cost"] : kEmpty, source, "cost");
    t.cost_ = tune::CostOptions::FromConfig(node);
  }
  t.options_ = ReadTuning(t.base_, source, args.controller);
  if (args.budget) t.options_.budget = *args.budget;
  if (args.seed) t.options_.seed = *args.seed;
  t.options_.Validate();
  t.scenarios_ = tune::ReadScenarios(t.base_.contains("scenarios") ? &t.base_["scenarios"] : nullptr, source);
  for (const auto& o : t.options_.set) io::ApplyOverride(t.base_, o);
  // The whole problem must build before we look inside the controller block.
  Build(t.base_, t.path_, t.controller_);

  const std::string block = "controllers." + t.controller_;
  for (size_t i = 0; i < t.options_.parameters.size(); ++i) {
    const tune::Parameter& p = t.options_.parameters[i];
    const std::string where = t.options_.location + ".parameters[" + std::to_string(i) + "].key";
    double value = 0;
    if (p.initial) {
      value = *p.initial;
    } else {
      const Json* current = Find(t.base_, block + "." + p.key);
      if (!current) {
        std::vector<std::string> keys;
        for (const auto& item : Find(t.base_, block)->items()) keys.push_back(item.key());
        const std::string near = NearestWord(p.key, keys);
        KOOPCTL_THROW(where << ": " << block << " has no key \"" << p.key << "\""
                             << (near.empty() ? "" : " (did you mean \"" + near + "\"?)")
                             << "; give \"initial\" to set a key the block leaves at its default");
      }
      const bool pair = current->is_array() && current->size() == 2 && (*current)[0].is_number() &&
                        (*current)[1].is_number();
      KOOPCTL_THROW_UNLESS(current->is_number() || pair,
                           where << ": " << block << "." << p.key
                                  << " is not a number or a per-joint pair: " << current->dump());
      if (current->is_number()) {
        value = current->get<double>();
      } else if (p.joint) {
        value = (*current)[*p.joint].get<double>();
      } else {
        KOOPCTL_THROW_UNLESS((*current)[0] == (*current)[1],
                             where << ": " << block << "." << p.key << " = " << current->dump()
                                    << " differs per joint; give \"joint\" or \"initial\"");
        value = (*current)[0].get<double>();
      }
      value = std::clamp(value, p.lower, p.upper);
    }
    t.initial_.push_back(value);
  }
  // Everything NLopt may ask for must build: each bound (others at the initial point), and each
  // scenario at the initial point. Errors say which parameter or scenario caused them.
  for (size_t i = 0; i < t.initial_.size(); ++i) {
    const tune::Parameter& p = t.options_.parameters[i];
    for (const double bound : {p.lower, p.upper}) {
      std::vector<double> values = t.initial_;
      values[i] = bound;
      try {
        Build(t.WithValues(values), t.path_, t.controller_);
      } catch (const InputError& e) {
        KOOPCTL_THROW(t.options_.location << ".parameters[" << i << "]: " << p.Label() << " = "
                             << bound << " is rejected: " << Bare(e));
      }
    }
  }
  for (size_t s = 0; s < t.scenarios_.size(); ++s) {
    Json json = t.base_;
    try {
      for (const auto& o : t.scenarios_[s].set) io::ApplyOverride(json, o);
      t.SetValues(json, t.initial_);
      Build(std::move(json), t.path_, t.controller_);
    } catch (const InputError& e) {
      KOOPCTL_THROW(source << ": scenarios[" << s << "] (" << t.scenarios_[s].name << "): " << Bare(e));
    }
  }
  return t;
}

void TuningProblem::SetValues(Json& problem, const std::vector<double>& values) const {
  KOOPCTL_DEMAND(values.size() == options_.parameters.size());
  for (size_t i = 0; i < values.size(); ++i) {
    const tune::Parameter& p = options_.parameters[i];
    const std::string path = "controllers." + controller_ + "." + p.key;
    Json value = values[i];
    if (p.joint) {
      // Read after the earlier parameters: kp[0] and kp[1] may both be tuned.
      const Json* current = Find(problem, path);
      value = current && current->is_array() ? *current : Json::array({current ? *current : value, current ? *current : value});
      value[*p.joint] = values[i];
    }
    io::ApplyOverride(problem, path + "=" + value.dump());
  }
}

Json TuningProblem::WithValues(const std::vector<double>& values) const {
  Json json = base_;
  SetValues(json, values);
  return json;
}

TuningProblem::Evaluation TuningProblem::Evaluate(const std::vector<double>& values) const {
  Evaluation e;
  for (const auto& scenario : scenarios_) {
    Json json = base_;
    for (const auto& o : scenario.set) io::ApplyOverride(json, o);
    SetValues(json, values);
    io::Problem problem = Build(std::move(json), path_, controller_);
    const RunOutcome run = RunController(problem, problem.controllers.front());
    e.scenarios.push_back(tune::EvaluateRunCost(cost_, run.summary, problem.simulation.t_final));
    e.cost += scenario.weight * e.scenarios.back().cost;
  }
  return e;
}

namespace {

Json ScenarioTerms(const TuningProblem& t, const TuningProblem::Evaluation& e) {
  Json out = Json::array();
  for (size_t s = 0; s < e.scenarios.size(); ++s) {
    Json terms = e.scenarios[s].ToJson();
    terms["name"] = t.scenarios()[s].name;
    terms["weight"] = t.scenarios()[s].weight;
    terms["weighted_cost"] = t.scenarios()[s].weight * e.scenarios[s].cost;
    out.push_back(std::move(terms));
  }
  return out;
}

}  // namespace

Json Tune(const TuneArgs& args) {
  io::GuardOutputs({args.problem}, {args.out});
  const TuningProblem t = TuningProblem::Load(args);
  const tune::TuneSummary summary =
      tune::Minimize(t.options(), t.initial(), [&](const std::vector<double>& v) { return t.Evaluate(v).cost; });
  if (!summary.usable) throw RunError(t.options().location + ": " + summary.BriefReport());
  // Re-evaluated for their cost terms; the simulation is deterministic, so they must agree.
  const TuningProblem::Evaluation initial = t.Evaluate(summary.initial_values);
  const TuningProblem::Evaluation best = t.Evaluate(summary.best_values);
  KOOPCTL_DEMAND(initial.cost == summary.initial_cost && best.cost == summary.best_cost);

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
  const std::string trajectory = t.controller() + ".csv";
  Json result;
  result["koopctl_version"] = kVersion;
  result["command"] = "tune";
  result["problem"] = args.problem.generic_string();
  result["controller"] = t.controller();
  result["overrides"] = args.overrides;
  const Json settings = t.options().ToJson();
  for (const auto& item : settings.items()) result[item.key()] = item.value();
  result["cost"] = t.cost().ToJson();
  result["scenarios"] = Json::array();
  for (const auto& s : t.scenarios()) result["scenarios"].push_back(s.ToJson());
  result["parameters"] = parameters;
  result["status"] = summary.status;
  result["message"] = summary.message;
  result["evaluations"] = summary.evaluations;
  result["initial"] = {{"cost", summary.initial_cost}, {"values", summary.initial_values},
                       {"scenarios", ScenarioTerms(t, initial)}};
  result["best"] = {{"cost", summary.best_cost}, {"values", summary.best_values},
                    {"scenarios", ScenarioTerms(t, best)}};
  result["cost_ratio"] = summary.best_cost > 0 ? Json(summary.initial_cost / summary.best_cost) : Json(nullptr);
  result["history"] = summary.ToJson()["history"];
  result["outputs"] = {{"tuned_problem", "tuned_problem.json"}, {"report", "report.json"}, {"trajectory", trajectory}};
  result["reproduce"] = "koopctl simulate tuned_problem.json --controllers " + t.controller();

  // The tuned problem, nominal (no scenario overrides), as `simulate` would run it.
  Json tuned = t.WithValues(summary.best_values);
  io::Problem problem = Build(tuned, args.problem, t.controller());
  RunOutcome run = RunController(problem, problem.controllers.front());
  RebasePaths(tuned, args.problem.parent_path(), args.out);
  Json report;
  report["koopctl_version"] = kVersion;
  report["command"] = "tune";
  report["problem"] = tuned;
  report["runs"] = Json::array({run.summary});

  io::OutputSet out;
  out.AddJson(args.out / "tune.json", result);
  out.AddJson(args.out / "tuned_problem.json", tuned);
  out.AddJson(args.out / "report.json", report);
  out.Add(args.out / trajectory, std::move(run.trajectory));
  out.Commit();
  return result;
}

}  // namespace koopctl::app
