#include "koopctl/tune/tuner.hpp"

#include <nlopt.hpp>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <sstream>

#include "koopctl/core/error.hpp"
#include "koopctl/core/random.hpp"
#include "tuner_options.hpp"

namespace koopctl::tune {
namespace {

using internal::Algorithms;
using internal::Explain;
using internal::Inner;

// Search space: z = ln θ for log parameters, z = θ otherwise.
double ToSearch(const Parameter& p, double v) { return p.log ? std::log(v) : v; }
double FromSearch(const Parameter& p, double z) { return p.log ? std::exp(z) : z; }

// True if `a` is a better point than `b` (the order of the file comment).
bool Better(const Point& a, const Point& b) {
  const bool fa = a.Feasible(), fb = b.Feasible();
  if (fa != fb) return fa;
  if (fa) return a.cost < b.cost;
  const double va = a.Violation(), vb = b.Violation();
  return va < vb || (va == vb && a.cost < b.cost);
}

struct Box {
  std::vector<double> lower, upper;
};

// Shared by the searches of a run: the progress count and the best point reported so far.
struct ProgressState {
  const Progress* callback = nullptr;
  long budget = 0;
  std::mutex mutex;
  long done = 0;
  Point best;
  void Report(const Point& p) {
    if (callback == nullptr || !*callback) return;
    const std::lock_guard<std::mutex> lock(mutex);
    ++done;
    if (Better(p, best)) best = p;
    (*callback)(done, budget, best.cost, best.Feasible());
  }
};

struct SearchResult {
  std::vector<Evaluation> history;  // index, stage, start filled in by the caller
  nlopt::result result = nlopt::FAILURE;
  std::exception_ptr error;
};

struct SearchContext {
  const TuningOptions* options;
  const Objective* objective;
  ProgressState* progress;
  SearchResult* out;
  size_t m;
  std::vector<double> last_z;  // the constraint callback reuses the objective's evaluation
  Point last;
};

std::vector<double> Natural(const TuningOptions& o, unsigned dim, const double* zs) {
  std::vector<double> values(dim);
  for (unsigned i = 0; i < dim; ++i) {
    const Parameter& p = o.parameters[i];
    // exp(ln upper) can exceed upper by an ulp; the controller must see a value inside the box.
    values[i] = std::clamp(FromSearch(p, zs[i]), p.lower, p.upper);
  }
  return values;
}

// Evaluates at z (or returns the cached evaluation at the same z) and records it.
const Point& EvaluateAt(SearchContext& c, unsigned dim, const double* zs) {
  if (c.last_z.size() == dim && std::equal(c.last_z.begin(), c.last_z.end(), zs)) return c.last;
  std::vector<double> values = Natural(*c.options, dim, zs);
  try {
    c.last = (*c.objective)(values);
  } catch (...) {
    // NLopt's C++ wrapper would replace our exception by a generic one: keep it, stop, rethrow.
    c.out->error = std::current_exception();
    throw nlopt::forced_stop();
  }
  KOOPCTL_DEMAND(c.last.g.size() == c.m);
  c.last_z.assign(zs, zs + dim);
  c.out->history.push_back({0, std::move(values), c.last.cost, c.last.g, 0, 0});
  c.progress->Report(c.last);
  return c.last;
}

double ObjectiveCallback(unsigned dim, const double* zs, double*, void* data) {
  return EvaluateAt(*static_cast<SearchContext*>(data), dim, zs).cost;
}

void ConstraintCallback(unsigned m, double* result, unsigned dim, const double* zs, double*, void* data) {
  const Point& p = EvaluateAt(*static_cast<SearchContext*>(data), dim, zs);
  std::copy(p.g.begin(), p.g.begin() + m, result);
}

// One NLopt run of `algorithm` from z with `budget` evaluations.
SearchResult Search(const TuningOptions& o, const std::string& algorithm, long budget, std::vector<double> z,
                    const Box& box, std::uint64_t seed, const Objective& objective, ProgressState& progress) {
  const unsigned n = static_cast<unsigned>(o.parameters.size());
  SearchResult out;
  SearchContext context{&o, &objective, &progress, &out, o.constraints.size(), {}, {}};
  const bool auglag = algorithm != Inner(algorithm);
  nlopt::opt opt(auglag ? nlopt::AUGLAG : Algorithms().at(algorithm), n);
  if (auglag) {
    nlopt::opt local(Algorithms().at(Inner(algorithm)), n);
    // AUGLAG's subproblems stop on the subsidiary's own tolerance; the outer budget bounds all.
    if (o.xtol_rel > 0) {
      local.set_xtol_rel(o.xtol_rel);
    } else {
      local.set_ftol_rel(1e-12);
    }
    opt.set_local_optimizer(local);
  }
  opt.set_lower_bounds(box.lower);
  opt.set_upper_bounds(box.upper);
  opt.set_min_objective(ObjectiveCallback, &context);
  if (!o.constraints.empty()) {
    opt.add_inequality_mconstraint(ConstraintCallback, &context, std::vector<double>(o.constraints.size(), 0.0));
  }
  opt.set_maxeval(static_cast<int>(budget));
  if (o.xtol_rel > 0) opt.set_xtol_rel(o.xtol_rel);
  nlopt::srand(static_cast<unsigned long>(seed));  // thread-local in NLopt: this search only
  double f_opt = 0;
  try {
    out.result = opt.optimize(z, f_opt);
  } catch (const std::exception&) {
    // NLopt reports negative results by exceptions (roundoff_limited, forced_stop, failure,
    // invalid_argument, bad_alloc); the code itself is kept by last_optimize_result().
    out.result = opt.last_optimize_result();
  }
  return out;
}

bool IsLocal(const std::string& algorithm) { return Inner(algorithm).rfind("LN_", 0) == 0; }

}  // namespace

std::string Parameter::Label() const { return joint ? key + "[" + std::to_string(*joint) + "]" : key; }

bool Point::Feasible() const {
  return std::all_of(g.begin(), g.end(), [](double v) { return v <= 0; });
}

double Point::Violation() const {
  double sum = 0;
  for (double v : g) sum += std::max(v, 0.0);
  return sum;
}

Json StageSummary::ToJson() const {
  return {{"algorithm", algorithm}, {"budget", budget}, {"evaluations", evaluations},
          {"starts", starts}, {"status", status}};
}

std::string TuneSummary::BriefReport() const {
  std::ostringstream s;
  s << "tune: " << status << " after " << evaluations << " evaluations, cost " << initial_cost << " -> "
    << best_cost << (best_feasible ? "" : " (infeasible)") << " (" << message << ")";
  return s.str();
}

Json TuneSummary::ToJson() const {
  Json history_json = Json::array();
  for (const auto& e : history) {
    Json entry{{"evaluation", e.index}, {"parameters", e.values}, {"cost", e.cost}};
    if (!e.g.empty()) entry["constraints"] = e.g;
    entry["stage"] = e.stage;
    entry["start"] = e.start;
    history_json.push_back(std::move(entry));
  }
  Json stages_json = Json::array();
  for (const auto& s : stages) stages_json.push_back(s.ToJson());
  return {{"status", status},
          {"nlopt_status", nlopt_status},
          {"message", message},
          {"usable", usable},
          {"evaluations", evaluations},
          {"initial_cost", initial_cost},
          {"best_cost", best_cost},
          {"initial_values", initial_values},
          {"best_values", best_values},
          {"best_feasible", best_feasible},
          {"stages", stages_json},
          {"history", history_json}};
}

TuneSummary Minimize(const TuningOptions& options, const std::vector<double>& initial, const Objective& objective,
                     const Progress& progress, bool collective) {
  options.Validate();
  const size_t n = options.parameters.size();
  KOOPCTL_DEMAND(initial.size() == n);
  TuneSummary summary;
  summary.initial_values = initial;
  const Point first = objective(initial);
  KOOPCTL_DEMAND(first.g.size() == options.constraints.size());
  summary.initial_cost = first.cost;
  summary.initial_g = first.g;
  summary.initial_feasible = first.Feasible();
  Point best = first;
  summary.best_values = initial;

  Box box{std::vector<double>(n), std::vector<double>(n)};
  for (size_t i = 0; i < n; ++i) {
    const Parameter& p = options.parameters[i];
    box.lower[i] = ToSearch(p, p.lower);
    box.upper[i] = ToSearch(p, p.upper);
  }
  ProgressState state;
  state.callback = &progress;
  state.budget = options.budget;
  state.best = first;

  const std::vector<long> budgets = options.StageBudgets();
  for (size_t stage = 0; stage < options.algorithms.size(); ++stage) {
    const std::string& algorithm = options.algorithms[stage];
    const long starts = IsLocal(algorithm) ? options.starts : 1;
    std::vector<std::vector<double>> z0(static_cast<size_t>(starts));
    for (long k = 0; k < starts; ++k) {
      auto& z = z0[static_cast<size_t>(k)];
      z.resize(n);
      const std::uint64_t id = 65536 * stage + static_cast<std::uint64_t>(k);
      Rng rng(SubSeed(options.seed, 2 * id + 1));
      for (size_t i = 0; i < n; ++i) {
        // Start 0 continues from the best point so far; the others are drawn in the box.
        z[i] = k == 0 ? std::clamp(ToSearch(options.parameters[i], summary.best_values[i]), box.lower[i], box.upper[i])
                      : rng.Uniform(box.lower[i], box.upper[i]);
      }
    }
    std::vector<SearchResult> results(static_cast<size_t>(starts));
    const auto run = [&](long k) {
      const long share = budgets[stage] / starts + (k == 0 ? budgets[stage] % starts : 0);
      const std::uint64_t id = 65536 * stage + static_cast<std::uint64_t>(k);
      results[static_cast<size_t>(k)] =
          Search(options, algorithm, share, z0[static_cast<size_t>(k)], box, SubSeed(options.seed, 2 * id), objective, state);
    };
    if (starts == 1 || collective) {
      for (long k = 0; k < starts && !results[static_cast<size_t>(k > 0 ? k - 1 : 0)].error; ++k) run(k);
    } else {
      tbb::parallel_for(0L, starts, [&](long k) { run(k); });
    }
    StageSummary stage_summary{algorithm, budgets[stage], 0, starts, {}};
    for (long k = 0; k < starts; ++k) {
      SearchResult& r = results[static_cast<size_t>(k)];
      if (r.error) std::rethrow_exception(r.error);
      stage_summary.status.push_back(nlopt_result_to_string(static_cast<nlopt_result>(r.result)));
      stage_summary.evaluations += static_cast<long>(r.history.size());
      for (Evaluation& e : r.history) {
        e.index = static_cast<long>(summary.history.size()) + 1;
        e.stage = static_cast<int>(stage);
        e.start = static_cast<int>(k);
        const Point p{e.cost, e.g};
        if (Better(p, best)) {  // strict: ties keep the earlier point, so the result is unambiguous
          best = p;
          summary.best_values = e.values;
        }
        summary.history.push_back(std::move(e));
      }
      if (k == 0) {
        summary.nlopt_status = stage_summary.status.back();
        summary.message = Explain(r.result);
        summary.usable = r.result > 0 || r.result == nlopt::ROUNDOFF_LIMITED;
      }
    }
    summary.stages.push_back(std::move(stage_summary));
  }
  summary.evaluations = static_cast<long>(summary.history.size());
  summary.best_cost = best.cost;
  summary.best_g = best.g;
  summary.best_feasible = best.Feasible();
  summary.status = summary.nlopt_status;
  if (!summary.best_feasible) {
    summary.status = "INFEASIBLE";
    summary.message = "no point met every constraint; the best is the least infeasible (NLopt: " +
                      summary.nlopt_status + ", " + summary.message + ")";
  }
  if (!summary.usable && summary.history.empty()) {
    throw RunError(options.location + ": " + options.algorithms.front() + " failed before any evaluation: " +
                   summary.nlopt_status + " (" + summary.message + ")");
  }
  return summary;
}

TuneSummary Minimize(const TuningOptions& options, const std::vector<double>& initial,
                     const ScalarObjective& objective) {
  KOOPCTL_DEMAND(options.constraints.empty());
  return Minimize(options, initial, Objective([&](const std::vector<double>& v) { return Point{objective(v), {}}; }));
}

}  // namespace koopctl::tune
