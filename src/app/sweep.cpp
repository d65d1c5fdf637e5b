#include "koopctl/app/sweep.hpp"

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

#include "koopctl/app/plot.hpp"
#include "koopctl/app/tune.hpp"
#include "koopctl/core/csv.hpp"
#include "koopctl/core/dist.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/io/output.hpp"
#include "koopctl/io/problem.hpp"
#include "koopctl/koopman/model.hpp"
#include "koopctl/report/metrics.hpp"
#include "koopctl/sim/simulation.hpp"
#include "koopctl/tune/cost.hpp"
#include "koopctl/tune/scenarios.hpp"
#include "koopctl/version.hpp"
#include "guard.hpp"

namespace koopctl::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

double SweepSeconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

// The message of a nested InputError without its "koopctl: " prefix, to wrap it in context.
std::string Bare(const InputError& e) {
  const std::string what = e.what();
  const std::string prefix = "koopctl: ";
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

// The per-joint metrics, in the order of report/metrics.hpp, as a column family each.
struct Family {
  const char* name;
  JointVec report::Metrics::*field;
};
constexpr Family kFamilies[] = {
    {"iae", &report::Metrics::iae},
    {"ise", &report::Metrics::ise},
    {"itae", &report::Metrics::itae},
    {"rmse", &report::Metrics::rmse},
    {"max_abs_error", &report::Metrics::max_abs_error},
    {"effort", &report::Metrics::effort},
    {"max_abs_torque", &report::Metrics::max_abs_torque},
    {"torque_variation", &report::Metrics::torque_variation},
    {"saturation_time", &report::Metrics::saturation_time},
    {"max_abs_commanded_torque", &report::Metrics::max_abs_commanded_torque},
    {"oscillation", &report::Metrics::oscillation},
};
// The cost of tune/cost.hpp, term by term: every run counts (a diverged run costs the penalty).
constexpr const char* kCostColumns[] = {"cost", "tracking_cost", "effort_cost", "variation_cost", "divergence_cost"};

// A row's numbers: status (1 ok, 0 diverged), t_end, the cost columns, then the metric columns.
struct Layout {
  int joints = 0;
  std::vector<double> error_times;
  std::vector<std::string> metric_names;  // the metric columns
  std::vector<std::string> families;      // one box plot each: "cost", "iae", ..., "error_at_4"
  std::vector<std::vector<int>> family_columns;  // per family, its columns in the row's numbers
  size_t width() const { return 2 + std::size(kCostColumns) + metric_names.size(); }

  Layout(int n, std::vector<double> times) : joints(n), error_times(std::move(times)) {
    const int first_metric = 2 + static_cast<int>(std::size(kCostColumns));
    families.push_back("cost");
    family_columns.push_back({2});
    const auto add_family = [&](const std::string& name) {
      families.push_back(name);
      family_columns.emplace_back();
      for (int j = 1; j <= joints; ++j) {
        family_columns.back().push_back(first_metric + static_cast<int>(metric_names.size()));
        metric_names.push_back(name + "_" + std::to_string(j));
      }
    };
    for (const Family& f : kFamilies) add_family(f.name);
    for (const double t : error_times) add_family("error_at_" + FormatDouble(t));
    metric_names.push_back("duration");
  }
};

std::vector<double> RowValues(const Layout& layout, const sim::SimResult& r, const tune::CostTerms& cost,
                              const report::Metrics& m) {
  std::vector<double> row;
  row.reserve(layout.width());
  row.push_back(r.status == sim::SimStatus::kOk ? 1 : 0);
  row.push_back(r.t_end);
  for (const double v : {cost.cost, cost.tracking_cost, cost.effort_cost, cost.variation_cost, cost.divergence_cost}) {
    row.push_back(v);
  }
  const auto joint = [&](const JointVec& v, int j) { return j < v.size() ? v[j] : kMissing; };
  for (const Family& f : kFamilies) {
    for (int j = 0; j < layout.joints; ++j) row.push_back(joint(m.*(f.field), j));
  }
  for (const double t : layout.error_times) {
    const auto it = m.error_at.find(t);
    for (int j = 0; j < layout.joints; ++j) row.push_back(it == m.error_at.end() ? kMissing : joint(it->second, j));
  }
  row.push_back(m.duration);
  KOOPCTL_DEMAND(row.size() == layout.width());
  return row;
}

// The problem with --set, --scenarios and --seed applied, and its scenarios.
struct Study {
  Json base;
  tune::ScenarioSet scenarios;
  tune::CostOptions cost;
  std::vector<std::string> controllers;
  std::vector<std::string> draw_names;               // the draw columns
  std::vector<std::vector<double>> draws;            // per scenario, NaN where not drawn
};

Json ReadBase(const SweepArgs& args) {
  Json base = io::ReadProblemJson(args.problem, args.overrides);
  const std::string source = args.problem.string();
  if (args.scenarios || args.seed) {
    const std::string flag = args.scenarios ? "--scenarios" : "--seed";
    KOOPCTL_THROW_UNLESS(base.contains("scenarios") && base["scenarios"].is_object() &&
                             base["scenarios"].contains("sample") && base["scenarios"]["sample"].is_object(),
                         source << ": scenarios.sample: missing; " << flag
                                << " replaces the sample's count or seed, and the sample's ranges say what to draw");
    Json& sample = base["scenarios"]["sample"];
    if (args.scenarios) sample["count"] = *args.scenarios;
    if (args.seed) sample["seed"] = *args.seed;
  }
  return base;
}

// The draw columns: each sampled range, one column per component (path_1, path_2, ...).
void ReadDraws(Study* study) {
  const tune::ScenarioSample& sample = study->scenarios.sample;
  std::vector<size_t> widths;
  if (sample.count > 0) {
    for (const auto& item : sample.ranges.items()) {
      const Json& lo = item.value()[0];
      widths.push_back(lo.is_number() ? 0 : lo.size());
      if (lo.is_number()) {
        study->draw_names.push_back(item.key());
      } else {
        for (size_t i = 1; i <= lo.size(); ++i) study->draw_names.push_back(item.key() + "_" + std::to_string(i));
      }
    }
  }
  for (const tune::Scenario& s : study->scenarios.scenarios) {
    std::vector<double> d(study->draw_names.size(), kMissing);
    if (s.sampled) {
      KOOPCTL_DEMAND(s.set.size() == widths.size());
      size_t at = 0;
      for (size_t k = 0; k < s.set.size(); ++k) {
        const Json value = Json::parse(s.set[k].substr(s.set[k].find('=') + 1));
        if (widths[k] == 0) {
          d[at++] = value.get<double>();
        } else {
          for (const auto& v : value) d[at++] = v.get<double>();
        }
      }
    }
    study->draws.push_back(std::move(d));
  }
}

// Inline model recipes run once, on the nominal plant, and are kept by the recipe's location
// (controllers.NAME.model): every scenario's build then reuses the model.
struct Models {
  std::map<std::string, Json> json;  // by controller name
  std::map<std::string, std::shared_ptr<const koopman::KoopmanModel>> built;
  bool frozen = false;  // after the nominal build: scenario builds only read
  io::LoadOptions Options(std::vector<std::string> only) {
    io::LoadOptions load;
    load.only = std::move(only);
    load.build_model = [this](ConfigNode& recipe, const model::ManipulatorPlant& plant,
                              const sim::SimOptions& integration) {
      const std::string key = recipe.Location();  // "FILE: controllers.NAME.model"
      if (const auto it = built.find(key); it != built.end()) return it->second;
      KOOPCTL_DEMAND(!frozen);
      const std::string prefix = "controllers.", suffix = ".model";
      const size_t at = key.rfind(prefix);
      KOOPCTL_DEMAND(at != std::string::npos && key.size() > at + prefix.size() + suffix.size());
      const std::string name = key.substr(at + prefix.size(), key.size() - at - prefix.size() - suffix.size());
      json[name] = RunModelRecipe(recipe, plant, integration);
      return built[key] = std::make_shared<const koopman::KoopmanModel>(koopman::KoopmanModel::FromJson(json[name], key));
    };
    return load;
  }
};

// Progress on stderr, rank 0 only: one line rewritten in place on a terminal, else a line every
// tenth of the runs. With several ranks rank 0 sees its own runs and how far the dealing is, and
// shows the latter.
class SweepProgress {
 public:
  SweepProgress(bool show, size_t total, Clock::time_point start)
      : show_(show && dist::IsRoot()), tty_(isatty(fileno(stderr)) != 0), total_(total), start_(start) {}
  // Ends a line left open on a terminal (with several ranks rank 0 runs only part of the total).
  void Finish() {
    if (show_ && tty_ && done_.load() < total_) std::fprintf(stderr, "\n");
  }
  // The first pair of the chunk rank 0 took last (main thread).
  void Dealt(size_t first) { dealt_ = first; }
  void Done() {
    const size_t own = ++done_;
    if (!show_) return;
    const size_t done = dist::Size() > 1 ? std::max(own, dealt_.load()) : own;
    const size_t step = std::max<size_t>(1, total_ / 10);
    if (!tty_ && done % step != 0 && done != total_) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    const double elapsed = SweepSeconds(start_);
    const double eta = elapsed / static_cast<double>(done) * static_cast<double>(total_ - done);
    std::fprintf(stderr, "%ssweep: run %zu/%zu%s  elapsed %.0f s  ETA %.0f s%s", tty_ ? "\r" : "", done, total_,
                 dist::Size() > 1 ? " (dealt)" : "", elapsed, eta, tty_ ? "   " : "\n");
    if (tty_ && done == total_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  bool show_, tty_;
  size_t total_;
  Clock::time_point start_;
  std::atomic<size_t> done_{0}, dealt_{0};
  std::mutex mutex_;
};

// Runs scenario x controller pairs [first, last) of `count`-controller rows; the rows' numbers
// back to back, in pair order.
// On a failure, *failed is the failing pair (the lowest one, whatever the threads' timing).
std::vector<double> EvaluateShare(const SweepArgs& args, const Study& study, Models& models, const Layout& layout,
                                  size_t first, size_t last, SweepProgress& progress, size_t* failed) {
  const size_t n = last - first, width = layout.width(), count = study.controllers.size();
  std::vector<double> rows(n * width);
  const std::string source = args.problem.string();
  const auto run = [&](size_t i) {
    const size_t pair = first + i, s = pair / count, c = pair % count;
    const tune::Scenario& scenario = study.scenarios.scenarios[s];
    io::Problem p;
    try {
      Json json = study.base;
      for (const auto& o : scenario.set) io::ApplyOverride(json, o);
      p = io::LoadProblemJson(std::move(json), args.problem, models.Options({study.controllers[c]}));
    } catch (const InputError& e) {
      KOOPCTL_THROW(source << ": scenarios[" << s << "] (" << scenario.name << "): " << Bare(e));
    }
    report::MetricsAccumulator metrics(p.error_times);
    control::Controller& controller = *p.controllers.front().controller;
    const sim::SimResult r = sim::Simulate(*p.plant, controller, *p.reference, *p.disturbance, p.initial_state,
                                           p.simulation, {metrics.AsObserver()});
    const report::Metrics m = metrics.Result();
    const Json summary{{"status", sim::ToString(r.status)}, {"t_end", r.t_end}, {"metrics", m.ToJson()}};
    const tune::CostTerms cost = tune::EvaluateRunCost(study.cost, summary, p.simulation.t_final);
    const std::vector<double> row = RowValues(layout, r, cost, m);
    std::copy(row.begin(), row.end(), rows.begin() + static_cast<std::ptrdiff_t>(i * width));
    progress.Done();
  };
  // Each run writes its own slot. A failure is kept in its slot too, and runs after the first
  // failing one are skipped: the error reported is the lowest failing index's, whatever the
  // threads' timing. Isolated: a waiting thread never picks up an outer task.
  std::vector<std::exception_ptr> errors(n);
  std::atomic<size_t> first_failed{n};
  const auto guarded = [&](size_t i) {
    if (i > first_failed.load()) return;
    try {
      run(i);
    } catch (...) {
      errors[i] = std::current_exception();
      for (size_t f = first_failed.load(); i < f && !first_failed.compare_exchange_weak(f, i);) {
      }
    }
  };
  tbb::this_task_arena::isolate([&] { tbb::parallel_for(size_t{0}, n, guarded); });
  if (first_failed.load() < n) {
    *failed = first + first_failed.load();
    std::rethrow_exception(errors[first_failed.load()]);
  }
  return rows;
}

// n, mean, std, p5, p50, p95, worst of the finite values, in scenario order.
Json Statistics(std::vector<double> values, bool signed_error) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  const size_t n = values.size();
  Json out = {{"n", n}};
  if (n == 0) return out;
  double sum = 0;
  for (const double v : values) sum += v;
  const double mean = sum / static_cast<double>(n);
  double squares = 0;
  for (const double v : values) squares += (v - mean) * (v - mean);
  double worst = signed_error ? std::abs(values[0]) : values[0];
  for (const double v : values) worst = std::max(worst, signed_error ? std::abs(v) : v);
  std::sort(values.begin(), values.end());
  const auto percentile = [&](double q) {
    const double at = q * static_cast<double>(n - 1);
    const size_t lo = static_cast<size_t>(std::floor(at)), hi = std::min(n - 1, lo + 1);
    return values[lo] + (at - static_cast<double>(lo)) * (values[hi] - values[lo]);
  };
  out["mean"] = mean;
  out["std"] = n > 1 ? std::sqrt(squares / static_cast<double>(n - 1)) : 0.0;
  out["p5"] = percentile(0.05);
  out["p50"] = percentile(0.5);
  out["p95"] = percentile(0.95);
  out["worst"] = worst;
  return out;
}

std::string CsvCell(double v) { return std::isfinite(v) ? FormatDouble(v) : ""; }

std::string ScenariosCsv(const Study& study, const Layout& layout, const std::vector<double>& rows) {
  std::ostringstream csv;
  csv << "scenario,name,controller";
  for (const auto& d : study.draw_names) csv << "," << d;
  csv << ",status,t_end";
  for (const char* c : kCostColumns) csv << "," << c;
  for (const auto& m : layout.metric_names) csv << "," << m;
  csv << "\n";
  const size_t width = layout.width(), count = study.controllers.size();
  for (size_t pair = 0; pair * width < rows.size(); ++pair) {
    const size_t s = pair / count;
    const double* row = rows.data() + pair * width;
    csv << s << "," << study.scenarios.scenarios[s].name << "," << study.controllers[pair % count];
    for (const double d : study.draws[s]) csv << "," << CsvCell(d);
    csv << "," << (row[0] == 1 ? "ok" : "diverged");
    for (size_t k = 1; k < width; ++k) csv << "," << CsvCell(row[k]);
    csv << "\n";
  }
  return csv.str();
}

// The column index (1-based, as gnuplot counts) of row number k in scenarios.csv.
int CsvColumn(const Study& study, int k) {
  const int status_column = 4 + static_cast<int>(study.draw_names.size());
  return status_column + k;  // k = 0 is the status itself
}

// One figure per metric family; a box with no value (every run diverged before an error time)
// is left out, and a figure without any box too (gnuplot refuses an empty box plot).
std::vector<GnuplotFigure> BoxPlots(const Study& study, const Layout& layout, const std::vector<double>& rows) {
  std::vector<GnuplotFigure> figures;
  const int status = CsvColumn(study, 0);
  const size_t width = layout.width(), count = study.controllers.size();
  const auto has_value = [&](size_t c, int k, bool every_run) {
    for (size_t pair = c; pair * width < rows.size(); pair += count) {
      const double* row = rows.data() + pair * width;
      if ((every_run || row[0] == 1) && std::isfinite(row[k])) return true;
    }
    return false;
  };
  for (size_t f = 0; f < layout.families.size(); ++f) {
    const std::string& family = layout.families[f];
    const bool cost = family == "cost";
    std::ostringstream gp, tics;
    gp << "# " << family << " over the scenarios of a koopctl sweep (scenarios.csv), one box per controller"
       << (cost ? "" : " and joint") << "\n"
       << FigureTerminal() << "\nset output 'box_" << family << ".png'\n"
       << "set datafile separator ','\nset style data boxplot\nset style boxplot outliers pointtype 7\nset pointsize 0.4\n"
       << "set style fill solid 0.25 border -1\nset boxwidth 0.5\nunset key\nset grid ytics\n"
       << "set title '" << family << (cost ? " (every run; a diverged run costs the penalty)" : " (runs that completed)")
       << "'\n";
    std::ostringstream plot;
    int x = 0, boxes = 0;
    for (size_t c = 0; c < count; ++c) {
      const std::string& controller = study.controllers[c];
      for (size_t j = 0; j < layout.family_columns[f].size(); ++j) {
        ++x;
        const int k = layout.family_columns[f][j];
        const std::string label = cost ? controller : controller + " q" + std::to_string(j + 1);
        tics << (x > 1 ? ", " : "") << "'" << label << "' " << x;
        if (!has_value(c, k, cost)) continue;
        const std::string keep = cost ? "1" : "strcol(" + std::to_string(status) + ") eq 'ok'";
        plot << (boxes++ > 0 ? ", \\\n     " : "plot ") << "'scenarios.csv' skip 1 using (" << x << "):(strcol(3) eq '"
             << controller << "' && " << keep << " ? column(" << CsvColumn(study, k) << ") : NaN) lc " << x;
      }
    }
    if (boxes == 0) continue;
    gp << "set xtics (" << tics.str() << ") rotate by -30\nset xrange [0.3:" << x << ".7]\n" << plot.str() << "\n";
    figures.push_back({"box_" + family, gp.str(),
                       family + " per controller" + (cost ? "" : " and joint") + " over the scenarios (box plot)"});
  }
  return figures;
}

Json SweepSummary(const SweepArgs& args, const Study& study, const Layout& layout, const std::vector<double>& rows,
             const Json& figures, const Models& models) {
  Json out;
  out["koopctl_version"] = kVersion;
  out["command"] = "sweep";
  out["problem"] = args.problem.generic_string();
  out["overrides"] = args.overrides;
  out["controllers"] = study.controllers;
  out["scenario_count"] = study.scenarios.scenarios.size();
  out["seed"] = study.scenarios.sample.count > 0 ? Json(study.scenarios.sample.seed) : Json(nullptr);
  out["scenario_sample"] = study.scenarios.sample.count > 0 ? study.scenarios.sample.ToJson() : Json(nullptr);
  out["listed_scenarios"] = Json::array();
  for (const auto& s : study.scenarios.scenarios) {
    if (!s.sampled) out["listed_scenarios"].push_back(s.ToJson());
  }
  out["cost"] = study.cost.ToJson();
  out["statistics"] = "n, mean, std (n - 1), p5, p50, p95 (linear between order statistics), worst (largest; "
                      "largest |e| for error_at); cost columns over every run, metrics over the runs that completed";
  const size_t width = layout.width(), count = study.controllers.size(), pairs = rows.size() / width;
  Json per = Json::object();
  for (size_t c = 0; c < count; ++c) {
    Json entry;
    long runs = 0, diverged = 0;
    for (size_t pair = c; pair < pairs; pair += count) {
      ++runs;
      if (rows[pair * width] != 1) ++diverged;
    }
    entry["runs"] = runs;
    entry["diverged"] = diverged;
    Json columns = Json::object();
    const auto column = [&](size_t k, bool completed_only) {
      std::vector<double> values;
      for (size_t pair = c; pair < pairs; pair += count) {
        if (!completed_only || rows[pair * width] == 1) values.push_back(rows[pair * width + k]);
      }
      return values;
    };
    for (size_t k = 0; k < std::size(kCostColumns); ++k) columns[kCostColumns[k]] = Statistics(column(2 + k, false), false);
    for (size_t k = 0; k < layout.metric_names.size(); ++k) {
      const std::string& name = layout.metric_names[k];
      columns[name] = Statistics(column(2 + std::size(kCostColumns) + k, true), name.rfind("error_at_", 0) == 0);
    }
    entry["columns"] = columns;
    per[study.controllers[c]] = entry;
  }
  out["per_controller"] = per;
  out["figures"] = figures["figures"];
  Json model_files = Json::object();
  for (const auto& item : models.json) model_files[item.first] = item.first + "_model.json";
  out["outputs"] = {{"scenarios", "scenarios.csv"}, {"models", model_files}};
  return out;
}

std::vector<std::string> AllControllers(const Json& base, const std::string& source) {
  std::vector<std::string> names;
  if (base.contains("controllers") && base["controllers"].is_object()) {
    for (const auto& item : base["controllers"].items()) names.push_back(item.key());
  }
  KOOPCTL_THROW_UNLESS(!names.empty(), source << ": controllers: none to sweep");
  return names;
}

}  // namespace

Json Sweep(const SweepArgs& args) {
  const Clock::time_point start = Clock::now();
  const int threads = args.threads.value_or(tbb::info::default_concurrency());
  const tbb::global_control pool(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(std::max(1, threads)));
  const std::string source = args.problem.string();

  // Every rank reads and checks the whole input (the same on each), so that bad input fails
  // everywhere, before any run.
  Study study;
  Models models;
  std::unique_ptr<Layout> layout;
  dist::Checked([&] {
    KOOPCTL_THROW_UNLESS(threads >= 1, "--threads: expected >= 1, got " << threads);
    study.base = ReadBase(args);
    internal::GuardSweep(study.base, args.problem, args.out);
    study.controllers = args.controllers.empty() ? AllControllers(study.base, source) : args.controllers;
    for (size_t i = 0; i < study.controllers.size(); ++i) {
      for (size_t k = 0; k < i; ++k) {
        KOOPCTL_THROW_UNLESS(study.controllers[k] != study.controllers[i],
                             "--controllers: \"" << Echo(study.controllers[i]) << "\" is named twice");
      }
    }
    static const Json kEmpty = Json::object();
    ConfigNode cost(study.base.contains("cost") ? study.base["cost"] : kEmpty, source, "cost");
    study.cost = tune::CostOptions::FromConfig(cost);
    study.scenarios = tune::ReadScenarios(study.base.contains("scenarios") ? &study.base["scenarios"] : nullptr, source);
    ReadDraws(&study);
    // The nominal problem builds every controller (and runs the model recipes) once.
    const io::Problem nominal = io::LoadProblemJson(study.base, args.problem, models.Options(study.controllers));
    models.frozen = true;
    layout = std::make_unique<Layout>(nominal.plant->num_joints(), nominal.error_times);
  });

  // Pairs are dealt in chunks of one per thread, to whichever rank is free (dist::Dealer): rank 0
  // also gathers, writes and draws, and ranks share cores unevenly. Each rank sends back its
  // rows with their pair index, and rank 0 puts them in pair order, so that the bytes do not
  // depend on the dealing.
  const size_t pairs = study.scenarios.scenarios.size() * study.controllers.size();
  const size_t width = layout->width();
  SweepProgress progress(!args.quiet, pairs, Clock::now());
  std::vector<double> mine;  // per pair: its index, then its row
  const Clock::time_point runs_start = Clock::now();
  {
    // One process takes every pair at once (one parallel_for, no wait between chunks).
    dist::Dealer dealer(pairs, dist::Size() > 1 ? static_cast<size_t>(threads) : pairs);
    std::exception_ptr error;
    size_t failed = 0;
    try {
      while (const auto chunk = dealer.Next()) {
        progress.Dealt(chunk->first);
        failed = chunk->first;
        const std::vector<double> rows =
            EvaluateShare(args, study, models, *layout, chunk->first, chunk->second, progress, &failed);
        for (size_t pair = chunk->first; pair < chunk->second; ++pair) {
          mine.push_back(static_cast<double>(pair));  // exact: pair counts are far below 2^53
          const auto row = rows.begin() + static_cast<std::ptrdiff_t>((pair - chunk->first) * width);
          mine.insert(mine.end(), row, row + static_cast<std::ptrdiff_t>(width));
        }
      }
    } catch (...) {
      error = std::current_exception();
      dealer.Stop();  // the others take no more pairs
    }
    // The lowest failing pair's failure, as one process reports it.
    dist::CheckFirst(error, failed);
  }
  progress.Finish();
  const double run_seconds = SweepSeconds(runs_start);  // rank 0's share, and waiting for the others
  const std::vector<double> dealt = dist::GatherToRoot(mine);
  std::vector<double> rows;
  if (dist::IsRoot()) {
    KOOPCTL_DEMAND(dealt.size() == pairs * (width + 1));
    rows.resize(pairs * width);
    std::vector<bool> seen(pairs, false);
    for (size_t at = 0; at < dealt.size(); at += width + 1) {
      const auto pair = static_cast<size_t>(dealt[at]);
      KOOPCTL_DEMAND(pair < pairs && !seen[pair]);
      seen[pair] = true;
      std::copy(dealt.begin() + static_cast<std::ptrdiff_t>(at + 1), dealt.begin() + static_cast<std::ptrdiff_t>(at + 1 + width),
                rows.begin() + static_cast<std::ptrdiff_t>(pair * width));
    }
  }

  Json summary;
  dist::Checked([&] {
    if (!dist::IsRoot()) return;
    KOOPCTL_DEMAND(rows.size() == pairs * layout->width());
    const std::string csv = ScenariosCsv(study, *layout, rows);
    io::OutputSet out;
    out.Add(args.out / "scenarios.csv", csv);
    const Json figures = StageFigures(args.out, BoxPlots(study, *layout, rows), {{"scenarios.csv", csv}}, out);
    summary = SweepSummary(args, study, *layout, rows, figures, models);
    for (const auto& [name, file] : summary["outputs"]["models"].items()) {
      out.AddJson(args.out / file.get<std::string>(), models.json.at(name));
    }
    out.AddJson(args.out / "summary.json", summary);  // last: the set's mark (io::OutputSet)
    out.Commit();
    if (!args.quiet) {
      const std::string share =
          dist::Size() > 1 ? " (" + std::to_string(mine.size() / (width + 1)) + " on rank 0)" : std::string();
      std::fprintf(stderr, "sweep: %zu runs%s on %d rank(s) x %d thread(s): %.1f s of runs, %.1f s in all\n", pairs,
                   share.c_str(), dist::Size(), threads, run_seconds, SweepSeconds(start));
    }
  });
  return summary;
}

}  // namespace koopctl::app
