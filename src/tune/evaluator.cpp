#include "koopctl/tune/evaluator.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <map>
#include <memory>

#include "koopctl/control/factory.hpp"
#include "koopctl/core/dist.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/koopman/model.hpp"
#include "koopctl/sim/simulation.hpp"

namespace koopctl::tune {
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

std::string List(const std::vector<std::string>& names) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

std::vector<std::string> Keys(const Json& object) {
  std::vector<std::string> names;
  for (const auto& item : object.items()) names.push_back(item.key());
  return names;
}

// One scenario's results as doubles, self-delimiting (each vector, string and map led by its
// size), so that another rank's scenario comes back bit for bit: the cost terms, the metrics and
// the constraint values.
void PutVec(std::vector<double>& out, const JointVec& v) {
  out.push_back(static_cast<double>(v.size()));
  out.insert(out.end(), v.data(), v.data() + v.size());
}
JointVec TakeVec(const double*& at) {
  JointVec v(static_cast<Eigen::Index>(*at++));
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = *at++;
  return v;
}
void PutMap(std::vector<double>& out, const std::map<double, JointVec>& m) {
  out.push_back(static_cast<double>(m.size()));
  for (const auto& [t, v] : m) {
    out.push_back(t);
    PutVec(out, v);
  }
}
std::map<double, JointVec> TakeMap(const double*& at) {
  std::map<double, JointVec> m;
  for (auto n = static_cast<size_t>(*at++); n > 0; --n) {
    const double t = *at++;
    m[t] = TakeVec(at);
  }
  return m;
}
constexpr JointVec report::Metrics::*kMetricVecs[] = {
    &report::Metrics::iae, &report::Metrics::ise, &report::Metrics::itae, &report::Metrics::rmse,
    &report::Metrics::max_abs_error, &report::Metrics::effort, &report::Metrics::max_abs_torque,
    &report::Metrics::torque_variation, &report::Metrics::saturation_time, &report::Metrics::max_abs_commanded_torque,
    &report::Metrics::oscillation};
void PutScenario(std::vector<double>& out, const CostTerms& c, const report::Metrics& m, const std::vector<double>& values) {
  out.push_back(static_cast<double>(c.status.size()));
  for (const char ch : c.status) out.push_back(static_cast<double>(static_cast<unsigned char>(ch)));
  for (const double v : {c.t_end, c.t_final, c.tracking_cost, c.effort_cost, c.variation_cost, c.divergence_cost, c.cost}) {
    out.push_back(v);
  }
  for (const JointVec* v : {&c.tracking, &c.effort, &c.variation}) PutVec(out, *v);
  for (const auto field : kMetricVecs) PutVec(out, m.*field);
  out.push_back(m.max_abs_surface ? 1 : 0);
  if (m.max_abs_surface) PutVec(out, *m.max_abs_surface);
  PutMap(out, m.error_at);
  PutMap(out, m.max_abs_error_after);
  out.push_back(m.duration);
  out.push_back(static_cast<double>(values.size()));
  out.insert(out.end(), values.begin(), values.end());
}
void TakeScenario(const double*& at, CostTerms& c, report::Metrics& m, std::vector<double>& values) {
  c.status.assign(static_cast<size_t>(*at++), ' ');
  for (char& ch : c.status) ch = static_cast<char>(static_cast<unsigned char>(*at++));
  for (double* v : {&c.t_end, &c.t_final, &c.tracking_cost, &c.effort_cost, &c.variation_cost, &c.divergence_cost, &c.cost}) {
    *v = *at++;
  }
  for (JointVec* v : {&c.tracking, &c.effort, &c.variation}) *v = TakeVec(at);
  for (const auto field : kMetricVecs) m.*field = TakeVec(at);
  if (*at++ != 0) m.max_abs_surface = TakeVec(at);
  m.error_at = TakeMap(at);
  m.max_abs_error_after = TakeMap(at);
  m.duration = *at++;
  values.assign(at + 1, at + 1 + static_cast<std::ptrdiff_t>(*at));
  at += 1 + static_cast<std::ptrdiff_t>(values.size());
}

// The tuning block for `controller`: tuning.<controller>, or tuning itself when it holds
// `parameters` directly.
TuningOptions ReadTuning(const Json& problem, const std::string& source, const std::string& controller) {
  KOOPCTL_THROW_UNLESS(problem.contains("tuning") && problem["tuning"].is_object(),
                       source << ": tuning: missing; expected {\"" << controller << "\": {\"parameters\": [...]}}");
  const Json& tuning = problem["tuning"];
  if (tuning.contains("parameters")) {
    ConfigNode node(tuning, source, "tuning");
    return TuningOptions::FromConfig(node);
  }
  if (!tuning.contains(controller)) {
    const std::string near = NearestWord(controller, Keys(tuning));
    KOOPCTL_THROW(source << ": tuning: no block for controller \"" << controller << "\" (blocks: " << List(Keys(tuning))
                         << ")" << (near.empty() ? "" : "; did you mean \"" + near + "\"?"));
  }
  ConfigNode node(tuning[controller], source, "tuning." + controller);
  return TuningOptions::FromConfig(node);
}

}  // namespace

TuningProblem TuningProblem::Load(const TuningInput& input, const ModelRecipeRunner& recipes) {
  TuningProblem t;
  t.path_ = input.problem;
  t.controller_ = input.controller;
  const std::string source = input.problem.string();
  t.base_ = ReadJsonFile(input.problem);
  for (const auto& o : input.overrides) io::ApplyOverride(t.base_, o);

  const Json* controllers = Find(t.base_, "controllers");
  if (!controllers || !controllers->is_object() || !controllers->contains(input.controller)) {
    const std::vector<std::string> names = controllers && controllers->is_object() ? Keys(*controllers) : std::vector<std::string>{};
    const std::string near = NearestWord(input.controller, names);
    KOOPCTL_THROW("--controller: no controller \"" << input.controller << "\" in " << source << " (available: "
                                                   << List(names) << ")"
                                                   << (near.empty() ? "" : "; did you mean \"" + near + "\"?"));
  }
  {
    static const Json kEmpty = Json::object();
    ConfigNode node(t.base_.contains("cost") ? t.base_["cost"] : kEmpty, source, "cost");
    t.cost_ = CostOptions::FromConfig(node);
  }
  t.options_ = ReadTuning(t.base_, source, input.controller);
  if (input.budget) t.options_.budget = *input.budget;
  if (input.seed) t.options_.seed = *input.seed;
  t.options_.Validate();
  t.scenarios_ = ReadScenarios(t.base_.contains("scenarios") ? &t.base_["scenarios"] : nullptr, source);
  for (size_t i = 0; i < t.options_.set.size(); ++i) {
    io::ApplyOverride(t.base_, t.options_.set[i], t.options_.location + ".set[" + std::to_string(i) + "]");
  }
  t.error_after_ = ErrorAfterTimes(t.options_.constraints);

  // An inline model recipe runs once, on the nominal problem; every later build reuses the model.
  std::shared_ptr<const koopman::KoopmanModel> model;
  io::LoadOptions load;
  load.only = {t.controller_};
  load.build_model = [&](ConfigNode& recipe, const model::ManipulatorPlant& plant,
                         const sim::SimOptions& integration) {
    if (!model) {
      KOOPCTL_THROW_UNLESS(recipes != nullptr, recipe.Location() << ": an inline model recipe needs a recipe runner");
      t.model_json_ = recipes(recipe, plant, integration);
      ++t.identifications_;
      model = std::make_shared<const koopman::KoopmanModel>(
          koopman::KoopmanModel::FromJson(t.model_json_, recipe.Location()));
    }
    return model;
  };
  // The whole problem must build before we look inside the controller block.
  io::Problem nominal = io::LoadProblemJson(t.base_, t.path_, load);
  t.joints_ = nominal.plant->num_joints();
  t.options_.constraints = ExpandConstraints(t.options_.constraints, t.options_.location + ".constraints",
                                             t.joints_, nominal.plant->description());
  t.ReadInitialValues();
  t.CheckGains(*nominal.controllers.front().controller);
  for (size_t s = 0; s < t.scenarios().size(); ++s) {
    try {
      Json json = t.base_;
      for (const auto& o : t.scenarios()[s].set) io::ApplyOverride(json, o);
      t.built_.push_back(io::LoadProblemJson(std::move(json), t.path_, load));
      t.SetGains(*t.built_.back().controllers.front().controller->Clone(), t.initial_);
    } catch (const InputError& e) {
      KOOPCTL_THROW(source << ": scenarios[" << s << "] (" << t.scenarios()[s].name << "): " << Bare(e));
    }
  }
  return t;
}

void TuningProblem::ReadInitialValues() {
  const std::string block = "controllers." + controller_;
  for (size_t i = 0; i < options_.parameters.size(); ++i) {
    const Parameter& p = options_.parameters[i];
    const std::string where = options_.location + ".parameters[" + std::to_string(i) + "].key";
    if (p.initial) {
      initial_.push_back(*p.initial);
      continue;
    }
    const Json* current = Find(base_, block + "." + p.key);
    if (!current) {
      const std::string near = NearestWord(p.key, Keys(*Find(base_, block)));
      KOOPCTL_THROW(where << ": " << block << " has no key \"" << p.key << "\""
                          << (near.empty() ? "" : " (did you mean \"" + near + "\"?)")
                          << "; give \"initial\" to set a key the block leaves at its default");
    }
    bool per_joint = current->is_array() && !current->empty();
    if (per_joint) {
      for (const auto& v : *current) per_joint = per_joint && v.is_number();
    }
    KOOPCTL_THROW_UNLESS(current->is_number() || per_joint,
                         where << ": " << block << "." << p.key << " is not a number or one number per joint: "
                               << current->dump());
    double value = 0;
    if (current->is_number()) {
      value = current->get<double>();
    } else if (p.joint) {
      // One entry stands for every joint; otherwise the controller's build checked the count.
      value = (*current)[current->size() == 1 ? 0 : static_cast<size_t>(*p.joint)].get<double>();
    } else {
      for (const auto& v : *current) {
        KOOPCTL_THROW_UNLESS(v == (*current)[0], where << ": " << block << "." << p.key << " = " << current->dump()
                                                       << " differs per joint; give \"joint\" or \"initial\"");
      }
      value = (*current)[0].get<double>();
    }
    initial_.push_back(std::clamp(value, p.lower, p.upper));
  }
}

// Every parameter is a gain the controller can set, and every bound is accepted (others at the
// initial point): errors name the parameter, before any simulation.
void TuningProblem::CheckGains(const control::Controller& prototype) const {
  const std::vector<std::string> names = prototype.GainNames();
  for (size_t i = 0; i < options_.parameters.size(); ++i) {
    const Parameter& p = options_.parameters[i];
    const std::string where = options_.location + ".parameters[" + std::to_string(i) + "]";
    if (std::find(names.begin(), names.end(), p.key) == names.end()) {
      const std::string near = NearestWord(p.key, names);
      KOOPCTL_THROW(where << ".key: \"" << p.key << "\" is not a gain of the " << prototype.type()
                          << " controller that a tuner can set (gains: " << (names.empty() ? "none" : List(names)) << ")"
                          << (near.empty() ? "" : "; did you mean \"" + near + "\"?"));
    }
    for (const double bound : {p.lower, p.upper}) {
      std::vector<double> values = initial_;
      values[i] = bound;
      try {
        SetGains(*prototype.Clone(), values);
      } catch (const InputError& e) {
        KOOPCTL_THROW(where << ": " << p.Label() << " = " << bound << " is rejected: " << Bare(e));
      }
    }
  }
}

void TuningProblem::SetGains(control::Controller& controller, const std::vector<double>& values) const {
  KOOPCTL_DEMAND(values.size() == options_.parameters.size());
  const std::string where = path_.string() + ": controllers." + controller_;
  for (size_t i = 0; i < values.size(); ++i) {
    const Parameter& p = options_.parameters[i];
    controller.SetGain(p.key, p.joint ? *p.joint : -1, values[i], where);
  }
}

void TuningProblem::SetValues(Json& problem, const std::vector<double>& values) const {
  KOOPCTL_DEMAND(values.size() == options_.parameters.size());
  for (size_t i = 0; i < values.size(); ++i) {
    const Parameter& p = options_.parameters[i];
    const std::string path = "controllers." + controller_ + "." + p.key;
    Json value = values[i];
    if (p.joint) {
      // Read after the earlier parameters: kp[0] and kp[1] may both be tuned.
      const Json* current = Find(problem, path);
      const Json fill = current && current->is_array() && current->size() == 1 ? (*current)[0]
                        : current && !current->is_array()                       ? *current
                                                                                : value;
      value = current && current->is_array() && current->size() > 1 ? *current : Json::array();
      while (value.size() < static_cast<size_t>(joints_)) value.push_back(fill);
      value[static_cast<size_t>(*p.joint)] = values[i];
    }
    io::ApplyOverride(problem, path + "=" + value.dump());
  }
}

Json TuningProblem::WithValues(const std::vector<double>& values) const {
  Json json = base_;
  SetValues(json, values);
  // The tuned block as its declaration writes it: every key, defaults included, so that the file
  // states each gain and option the tuned run used.
  Json& block = json["controllers"][controller_];
  ConfigNode node(block, path_.string(), "controllers." + controller_);
  control::ControllerSpec spec = control::ReadController(node);
  schema::ResolveJointFields(&spec, joints_, node.Location(), "the tuned plant");  // one value per joint
  block = schema::WriteValue(spec);
  return json;
}

// Scenario s at `values`, into its own slots of e.
void TuningProblem::RunScenario(size_t s, const std::vector<double>& values, Evaluation& e) const {
  const io::Problem& p = built_[s];
  std::unique_ptr<control::Controller> controller = p.controllers.front().controller->Clone();
  SetGains(*controller, values);
  report::MetricsAccumulator metrics(p.error_times, error_after_);
  const sim::SimResult r = sim::Simulate(*p.plant, *controller, *p.reference, *p.disturbance, p.initial_state,
                                         p.simulation, {metrics.AsObserver()});
  e.metrics[s] = metrics.Result();
  const bool diverged = r.status != sim::SimStatus::kOk;
  const Json summary{{"status", sim::ToString(r.status)}, {"t_end", r.t_end}, {"metrics", e.metrics[s].ToJson()}};
  e.scenarios[s] = EvaluateRunCost(cost_, summary, p.simulation.t_final);
  e.values[s].clear();
  for (const Constraint& c : options_.constraints) {
    double v = c.Value(e.metrics[s], diverged);
    // A diverged run was not held for the rest of the horizon: count that time as saturated.
    if (diverged && c.metric == "saturation_time") v += std::max(0.0, p.simulation.t_final - r.t_end);
    e.values[s].push_back(v);
  }
}

// Serial reductions in scenario order: the same bits for every thread and rank count.
void TuningProblem::Reduce(Evaluation& e) const {
  const size_t n = built_.size();
  std::vector<double> costs(n), weights(n);
  for (size_t s = 0; s < n; ++s) {
    costs[s] = e.scenarios[s].cost;
    weights[s] = scenarios()[s].weight;
  }
  e.cost = options_.aggregate.Combine(costs, weights);
  e.g.clear();
  for (size_t i = 0; i < options_.constraints.size(); ++i) {
    double worst = e.values[0][i];
    for (size_t s = 1; s < n; ++s) worst = std::max(worst, e.values[s][i]);
    e.g.push_back(worst - options_.constraints[i].max);
  }
}

TuningProblem::Evaluation TuningProblem::Evaluate(const std::vector<double>& values) const {
  const size_t n = built_.size();
  Evaluation e;
  e.scenarios.resize(n);
  e.metrics.resize(n);
  e.values.resize(n);
  const auto run = [&](size_t s) { RunScenario(s, values, e); };
  if (n == 1) {
    run(0);
  } else {
    tbb::this_task_arena::isolate([&] { tbb::parallel_for(size_t{0}, n, run); });
  }
  Reduce(e);
  return e;
}

// Scenario s on rank s % ranks; every scenario's whole result gathered (to every rank, or to rank
// 0 alone), then the reduction of Evaluate.
TuningProblem::Evaluation TuningProblem::EvaluateSpread(const std::vector<double>& values, bool to_all) const {
  const size_t ranks = static_cast<size_t>(dist::Size()), rank = static_cast<size_t>(dist::Rank());
  const size_t n = built_.size();
  Evaluation e;
  e.scenarios.resize(n);
  e.metrics.resize(n);
  e.values.resize(n);
  std::vector<size_t> mine;
  for (size_t s = rank; s < n; s += ranks) mine.push_back(s);
  std::vector<double> local;
  dist::Checked([&] {
    tbb::this_task_arena::isolate(
        [&] { tbb::parallel_for(size_t{0}, mine.size(), [&](size_t k) { RunScenario(mine[k], values, e); }); });
    for (const size_t s : mine) PutScenario(local, e.scenarios[s], e.metrics[s], e.values[s]);
  });
  // Rank 0's scenarios, then rank 1's, ...
  const std::vector<double> all = to_all ? dist::GatherToAll(local) : dist::GatherToRoot(local);
  if (!to_all && !dist::IsRoot()) return e;
  const double* at = all.data();
  for (size_t r = 0; r < ranks; ++r) {
    for (size_t s = r; s < n; s += ranks) TakeScenario(at, e.scenarios[s], e.metrics[s], e.values[s]);
  }
  KOOPCTL_DEMAND(at == all.data() + all.size());
  Reduce(e);
  return e;
}

Point TuningProblem::EvaluatePoint(const std::vector<double>& values) const {
  if (dist::Size() == 1) return Evaluate(values).AsPoint();
  return EvaluateSpread(values, true).AsPoint();
}

TuningProblem::Evaluation TuningProblem::EvaluateOnRoot(const std::vector<double>& values) const {
  if (dist::Size() == 1) return Evaluate(values);
  return EvaluateSpread(values, false);
}

}  // namespace koopctl::tune
