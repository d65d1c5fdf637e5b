#include "koopctl/tune/tuner.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <sstream>

#include "koopctl/core/error.hpp"

namespace koopctl::tune {
namespace {

const std::map<std::string, nlopt::algorithm>& Algorithms() {
  static const std::map<std::string, nlopt::algorithm> table{
      {"LN_BOBYQA", nlopt::LN_BOBYQA},   {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD},
      {"LN_SBPLX", nlopt::LN_SBPLX},     {"LN_COBYLA", nlopt::LN_COBYLA},
      {"GN_CRS2_LM", nlopt::GN_CRS2_LM}, {"GN_DIRECT_L", nlopt::GN_DIRECT_L},
      {"GN_ISRES", nlopt::GN_ISRES}};
  return table;
}

std::string Explain(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "converged";
    case nlopt::STOPVAL_REACHED: return "reached the stop value";
    case nlopt::FTOL_REACHED: return "converged: the cost changed by less than the tolerance";
    case nlopt::XTOL_REACHED: return "converged: the step fell below xtol_rel";
    case nlopt::MAXEVAL_REACHED: return "used the whole evaluation budget; more may improve the cost";
    case nlopt::MAXTIME_REACHED: return "ran out of time";
    case nlopt::ROUNDOFF_LIMITED: return "stopped by round-off; the best point so far is kept";
    case nlopt::FORCED_STOP: return "stopped by the objective";
    case nlopt::INVALID_ARGS: return "NLopt rejected the problem setup";
    case nlopt::OUT_OF_MEMORY: return "NLopt ran out of memory";
    default: return "NLopt failed";
  }
}

// Search space: z = ln θ for log parameters, z = θ otherwise.
double ToSearch(const Parameter& p, double v) { return p.log ? std::log(v) : v; }
double FromSearch(const Parameter& p, double z) { return p.log ? std::exp(z) : z; }

}  // namespace

std::string Parameter::Label() const { return joint ? key + "[" + std::to_string(*joint) + "]" : key; }

const std::vector<std::string>& SupportedAlgorithms() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& entry : Algorithms()) out.push_back(entry.first);
    return out;
  }();
  return names;
}

bool IsStochastic(const std::string& algorithm) {
  return algorithm == "GN_CRS2_LM" || algorithm == "GN_ISRES";
}

TuningOptions TuningOptions::FromConfig(ConfigNode& node) {
  TuningOptions o;
  o.location = node.Location();
  const std::string algorithm_key = node.Where("algorithm");
  o.algorithm = node.String("algorithm", o.algorithm);
  if (!Algorithms().contains(o.algorithm)) {
    std::string list;
    for (const auto& name : SupportedAlgorithms()) list += (list.empty() ? "" : ", ") + name;
    const std::string near = NearestWord(o.algorithm, SupportedAlgorithms());
    KOOPCTL_THROW(algorithm_key << ": unsupported algorithm \"" << o.algorithm << "\""
                                << (near.empty() ? "" : " (did you mean \"" + near + "\"?)")
                                << "; supported: " << list);
  }
  o.budget = node.Integer("budget", o.budget, Range::Closed(1, 1e7));
  o.xtol_rel = node.Number("xtol_rel", o.xtol_rel, Range::NonNegative());
  o.seed = static_cast<std::uint64_t>(node.Integer("seed", 0, Range::NonNegative()));
  if (const Json* set = node.Optional("set")) {
    KOOPCTL_THROW_UNLESS(set->is_array(), node.Where("set") << ": expected a list of \"path=value\" strings");
    for (const auto& item : *set) {
      KOOPCTL_THROW_UNLESS(item.is_string(), node.Where("set") << ": expected \"path=value\", got " << item.dump());
      o.set.push_back(item.get<std::string>());
    }
  }
  const Json& list = node.Raw("parameters");
  KOOPCTL_THROW_UNLESS(list.is_array() && !list.empty(),
                       node.Where("parameters") << ": expected a non-empty list of {\"key\", \"lower\", \"upper\"}");
  for (size_t i = 0; i < list.size(); ++i) {
    ConfigNode item(list[i], node.source(), node.path() + ".parameters[" + std::to_string(i) + "]");
    Parameter p;
    p.key = item.String("key", std::nullopt);
    KOOPCTL_THROW_UNLESS(!p.key.empty() && p.key.front() != '.' && p.key.back() != '.',
                         item.Where("key") << ": expected a dotted key inside the controller block, got \"" << p.key << "\"");
    if (item.Has("joint")) p.joint = static_cast<int>(item.Integer("joint", std::nullopt, Range::Closed(0, 1)));
    p.lower = item.Number("lower", std::nullopt);
    p.upper = item.Number("upper", std::nullopt);
    p.log = item.Boolean("log", false);
    KOOPCTL_THROW_UNLESS(p.lower < p.upper, item.Where("lower") << ": expected lower < upper, got lower = "
                                                                << p.lower << ", upper = " << p.upper);
    KOOPCTL_THROW_UNLESS(!p.log || p.lower > 0, item.Where("lower") << ": a log-space parameter needs lower > 0, got "
                                                                    << p.lower);
    if (item.Has("initial")) {
      p.initial = item.Number("initial", std::nullopt, Range::Closed(p.lower, p.upper));
    }
    item.Finish();
    for (const auto& other : o.parameters) {
      KOOPCTL_THROW_UNLESS(other.Label() != p.Label() && !(other.key == p.key && (!other.joint || !p.joint)),
                           item.Where("key") << ": \"" << p.Label() << "\" overlaps \"" << other.Label() << "\"");
    }
    o.parameters.push_back(std::move(p));
  }
  node.Finish();
  o.Validate();
  return o;
}

void TuningOptions::Validate() const {
  KOOPCTL_THROW_UNLESS(Algorithms().contains(algorithm), location << ".algorithm: unsupported \"" << algorithm << "\"");
  KOOPCTL_THROW_UNLESS(budget >= 1, location << ".budget: expected >= 1, got " << budget);
  KOOPCTL_THROW_UNLESS(!parameters.empty(), location << ".parameters: nothing to tune");
}

Json TuningOptions::ToJson() const {
  return {{"algorithm", algorithm}, {"budget", budget}, {"xtol_rel", xtol_rel},
          {"seed", seed}, {"stochastic", IsStochastic(algorithm)}, {"set", set}};
}

std::string TuneSummary::BriefReport() const {
  std::ostringstream s;
  s << "tune: " << status << " after " << evaluations << " evaluations, cost " << initial_cost << " -> "
    << best_cost << " (" << message << ")";
  return s.str();
}

Json TuneSummary::ToJson() const {
  Json history_json = Json::array();
  for (const auto& e : history) history_json.push_back({{"evaluation", e.index}, {"parameters", e.values}, {"cost", e.cost}});
  return {{"status", status},         {"message", message},          {"usable", usable},
          {"evaluations", evaluations}, {"initial_cost", initial_cost}, {"best_cost", best_cost},
          {"initial_values", initial_values}, {"best_values", best_values}, {"history", history_json}};
}

TuneSummary Minimize(const TuningOptions& options, const std::vector<double>& initial, const Objective& objective) {
  options.Validate();
  const size_t n = options.parameters.size();
  KOOPCTL_DEMAND(initial.size() == n);
  TuneSummary summary;
  summary.initial_values = initial;
  summary.initial_cost = objective(initial);
  summary.best_values = initial;
  summary.best_cost = summary.initial_cost;

  std::vector<double> lower(n), upper(n), z(n);
  for (size_t i = 0; i < n; ++i) {
    const Parameter& p = options.parameters[i];
    lower[i] = ToSearch(p, p.lower);
    upper[i] = ToSearch(p, p.upper);
    z[i] = std::clamp(ToSearch(p, initial[i]), lower[i], upper[i]);
  }
  struct Context {
    const TuningOptions* options;
    const Objective* objective;
    TuneSummary* summary;
    std::exception_ptr error;
  } context{&options, &objective, &summary, nullptr};
  const auto f = [](unsigned dim, const double* zs, double*, void* data) -> double {
    auto& c = *static_cast<Context*>(data);
    std::vector<double> values(dim);
    for (unsigned i = 0; i < dim; ++i) {
      const Parameter& p = c.options->parameters[i];
      // exp(ln upper) can exceed upper by an ulp; the controller must see a value inside the box.
      values[i] = std::clamp(FromSearch(p, zs[i]), p.lower, p.upper);
    }
    double cost = 0;
    try {
      cost = (*c.objective)(values);
    } catch (...) {
      // NLopt's C++ wrapper would replace our exception by a generic one: keep it, stop, rethrow.
      c.error = std::current_exception();
      throw nlopt::forced_stop();
    }
    TuneSummary& s = *c.summary;
    s.history.push_back({static_cast<long>(s.history.size()) + 1, values, cost});
    if (cost < s.best_cost) {  // strict: ties keep the earlier point, so the result is unambiguous
      s.best_cost = cost;
      s.best_values = values;
    }
    return cost;
  };

  nlopt::opt opt(Algorithms().at(options.algorithm), static_cast<unsigned>(n));
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_min_objective(f, &context);
  opt.set_maxeval(static_cast<int>(options.budget));
  if (options.xtol_rel > 0) opt.set_xtol_rel(options.xtol_rel);
  nlopt::srand(static_cast<unsigned long>(options.seed));
  double f_opt = 0;
  nlopt::result result = nlopt::FAILURE;
  try {
    result = opt.optimize(z, f_opt);
  } catch (const std::exception&) {
    // NLopt reports negative results by exceptions (roundoff_limited, forced_stop, failure,
    // invalid_argument, bad_alloc); the code itself is kept by last_optimize_result().
    if (context.error) std::rethrow_exception(context.error);
    result = opt.last_optimize_result();
  }
  summary.evaluations = static_cast<long>(summary.history.size());
  summary.status = nlopt_result_to_string(static_cast<nlopt_result>(result));
  summary.message = Explain(result);
  summary.usable = result > 0 || result == nlopt::ROUNDOFF_LIMITED;
  if (!summary.usable && summary.history.empty()) {
    throw RunError(options.location + ": " + options.algorithm + " failed before any evaluation: " +
                   summary.status + " (" + summary.message + ")");
  }
  return summary;
}

}  // namespace koopctl::tune
