// The reproduction's tuning study: the paper's gains against gains tuned by `koopctl tune` on the
// paper's own problem, under its tuning blocks (a 50 N·m actuator limit for tuning only and
// saturation_time <= 0.02 s per joint), with a fixed budget and seed.

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "koopctl/app/reproduce_steps.hpp"
#include "koopctl/app/tune.hpp"
#include "koopctl/core/csv.hpp"

namespace koopctl::app {
namespace {

namespace fs = std::filesystem;

// The nominal scenario's numbers at one point (tune.json's "initial" or "best").
Json PointSummary(const Json& point) {
  const Json& nominal = point["scenarios"][0];
  return {{"values", point["values"]},
          {"cost", point["cost"]},
          {"feasible", point["feasible"]},
          {"saturation_time", nominal["saturation_time"]},
          {"max_abs_torque", nominal["max_abs_torque"]},
          {"max_abs_commanded_torque", nominal["max_abs_commanded_torque"]}};
}

// Best feasible cost after each evaluation over the initial (paper gains') cost; NaN until the
// first feasible point.
std::vector<double> Convergence(const Json& result) {
  const double initial = result["initial"]["cost"].get<double>();
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> ratio;
  for (const auto& e : result["history"]) {
    bool feasible = true;
    for (const auto& g : e.value("constraints", Json::array())) feasible = feasible && g.get<double>() <= 0;
    if (feasible) best = std::min(best, e["cost"].get<double>());
    ratio.push_back(std::isfinite(best) ? best / initial : std::numeric_limits<double>::quiet_NaN());
  }
  return ratio;
}

// evaluation, then one column per controller; a controller's last value holds after its run
// ends, and a cell is empty (gnuplot: missing) before its first feasible point.
std::string ConvergenceCsv(const std::vector<std::vector<double>>& columns) {
  size_t rows = 0;
  for (const auto& c : columns) rows = std::max(rows, c.size());
  std::ostringstream csv;
  csv << "evaluation";
  for (const auto& name : kTunedControllers) csv << ',' << name;
  csv << '\n';
  for (size_t k = 0; k < rows; ++k) {
    csv << k + 1;
    for (const auto& c : columns) {
      const double v = c.empty() ? std::numeric_limits<double>::quiet_NaN() : c[std::min(k, c.size() - 1)];
      csv << ',' << (std::isfinite(v) ? FormatDouble(v) : "");
    }
    csv << '\n';
  }
  return csv.str();
}

}  // namespace

Json StudyTuning(const fs::path& problem, long budget, const fs::path& dir, io::OutputSet& out) {
  const std::string folder = dir.filename().generic_string();
  Json study = {{"seed", kTuningSeed}, {"budget", budget}, {"controllers", Json::object()},
                {"convergence", folder + "/convergence.csv"}};
  std::vector<std::vector<double>> columns;
  for (const auto& name : kTunedControllers) {
    TuneArgs args;
    args.problem = problem;
    args.controller = name;
    args.budget = budget;
    args.seed = kTuningSeed;
    args.out = dir / name;
    args.quiet = true;
    TuneOutput tuned = RunTuning(args);
    // The thread count and wall times differ between runs; the reproduction's bytes must not.
    tuned.result.erase("timing");
    for (const auto& [path, content] : tuned.files.files()) {
      out.Add(path, path.filename() == "tune.json" ? io::DumpJson(tuned.result) : content);
    }
    const Json& r = tuned.result;
    Json labels = Json::array();
    for (const auto& p : r["parameters"]) labels.push_back(p["label"]);
    study["controllers"][name] = {{"status", r["status"]},
                                  {"evaluations", r["evaluations"]},
                                  {"identifications", r["identifications"]},
                                  {"parameters", labels},
                                  {"constraints", r["constraints"]},
                                  {"paper", PointSummary(r["initial"])},
                                  {"tuned", PointSummary(r["best"])},
                                  {"tuned_over_paper", r["best"]["cost"].get<double>() / r["initial"]["cost"].get<double>()},
                                  {"files", folder + "/" + name + "/"}};
    columns.push_back(Convergence(r));
    if (!study.contains("cost")) study["cost"] = r["cost"];  // the problem's cost block, shared by all three
  }
  out.Add(dir / "convergence.csv", ConvergenceCsv(columns));
  return study;
}

}  // namespace koopctl::app
