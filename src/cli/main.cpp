// koopctl: parses the command line and calls the library's commands (koopctl/app/commands.hpp).
// Exit status: 0 done; 2 bad usage or bad input (one line on stderr); 1 a run that could not
// complete.

#include <CLI/CLI.hpp>

#include <iostream>

#include "koopctl/app/collect.hpp"
#include "koopctl/app/commands.hpp"
#include "koopctl/app/identify.hpp"
#include "koopctl/app/reproduce.hpp"
#include "koopctl/app/schema.hpp"
#include "koopctl/app/select.hpp"
#include "koopctl/app/sweep.hpp"
#include "koopctl/app/plot.hpp"
#include "koopctl/app/tune.hpp"
#include "koopctl/koopman/validate.hpp"
#include "koopctl/core/config.hpp"
#include "koopctl/core/dist.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/core/resources.hpp"
#include "koopctl/version.hpp"

namespace {

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? comma : comma - start);
    if (!item.empty()) out.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

// A report's "warnings" (questionable but accepted input), one line each on stderr.
void PrintWarnings(const koopctl::Json& report) {
  for (const auto& w : report.value("warnings", koopctl::Json::array())) {
    std::cerr << "koopctl: warning: " << koopctl::BoundMessage(w.get<std::string>()) << "\n";
  }
}

}  // namespace

// Set when a rank fails alone while the others may wait for it (src/cli/main.cpp main()).
bool failed_alone = false;

int Main(int argc, char** argv) {
  CLI::App app{"koopctl: data-driven control of robot manipulators (PID, FOSMC, Koopman KFOSMC)"};
  app.set_version_flag("--version", koopctl::kVersion);
  app.require_subcommand(1);

  koopctl::app::SimulateArgs simulate;
  std::string controllers;
  auto* sim = app.add_subcommand("simulate", "Simulate a problem's controllers; write report.json and trajectories");
  sim->add_option("problem", simulate.problem, "Problem file (JSON)")->required();
  sim->add_option("--controllers", controllers, "Comma-separated subset of controllers to run");
  sim->add_option("--set", simulate.overrides, "Override a problem key: path=value (value as JSON)");
  sim->add_option("--out", simulate.out, "Output folder")->required();

  koopctl::app::CollectArgs collect;
  auto* col = app.add_subcommand("collect", "Excite the plant per the problem's collect block; write training data");
  col->add_option("problem", collect.problem, "Problem file (JSON) with a collect block")->required();
  col->add_option("--set", collect.overrides, "Override a problem key: path=value (value as JSON)");
  col->add_option("--out", collect.out, "Output CSV")->required();

  koopctl::app::IdentifyArgs identify;
  auto* idf = app.add_subcommand("identify", "Fit a Koopman model (DMD, EDMD, EDMDc) to trajectory CSVs");
  idf->add_option("data", identify.data, "Trajectory CSV files")->required();
  idf->add_option("--config", identify.config, "Identification config (JSON)")->required();
  idf->add_option("--out", identify.out, "Output model (JSON)")->required();
  bool identify_quiet = false;
  idf->add_flag("--quiet", identify_quiet, "Do not print the fit's summary on stderr");
  idf->add_option("--lifted", identify.lifted, "Also write the lifted regressors of every sample (CSV)");
  int identify_threads = 0;
  auto* identify_threads_opt = idf->add_option("--threads", identify_threads, "Worker threads (default: the core count; the model is identical for every count and under mpirun for every rank count)")->check(CLI::Range(1, 4096));

  koopctl::app::ValidateArgs validate;
  auto* val = app.add_subcommand("validate", "N-step prediction error of a model on trajectory CSVs");
  val->add_option("model", validate.model, "Model file (JSON)")->required();
  val->add_option("data", validate.data, "Trajectory CSV files")->required();
  std::string horizons = "1";
  val->add_option("--horizon", horizons, "Prediction horizons in samples: N, N1,N2,... or A:B")->capture_default_str();
  val->add_option("--predictions", validate.predictions, "Also write predicted and true states per window (CSV)");
  val->add_option("--out", validate.out, "Output report (JSON)")->required();

  koopctl::app::SelectArgs select;
  bool select_quiet = false;
  auto* sel = app.add_subcommand("select", "Choose identification settings by cross-validation over whole episodes");
  sel->add_option("data", select.data, "Trajectory CSV files")->required();
  sel->add_option("--config", select.config, "Identification config (JSON): the base of every candidate")->required();
  sel->add_option("--grid", select.grid, "A key and its candidate values: path=[v1,v2,...] (repeatable)")->required();
  sel->add_option("--folds", select.folds, "Folds (whole episodes, episode i in fold i mod K)")->capture_default_str()->check(CLI::Range(2, 1000000));
  sel->add_option("--horizon", select.horizon, "Prediction horizon of the held-out score")->capture_default_str()->check(CLI::Range(1, 100000000));
  sel->add_option("--threads", select.threads, "Threads (default: every core; same result for any)")->check(CLI::Range(1, 4096));
  sel->add_flag("--quiet", select_quiet, "Do not print the table on stderr");
  sel->add_option("--out", select.out, "Output folder")->required();

  koopctl::app::ReproduceArgs reproduce;
  auto* rep = app.add_subcommand("reproduce", "The seed paper's study: runs, variants, and a table of its claims");
  rep->add_option("--problem", reproduce.problem, "The paper's problem file")->capture_default_str();
  rep->add_option("--out", reproduce.out, "Output folder")->capture_default_str();
  rep->add_option("--tuning-budget", reproduce.tuning_budget, "Evaluations per controller in the tuning study")
      ->check(CLI::Range(1L, 100000000L))
      ->capture_default_str();
  rep->add_option("--compare", reproduce.compare,
                  "Then compare --out with this committed reproduction (e.g. results/paper); exit 1 if they differ");
  rep->add_option("--rtol", reproduce.tolerance.rtol, "--compare: relative tolerance on numbers")->capture_default_str();
  rep->add_option("--atol", reproduce.tolerance.atol, "--compare: absolute tolerance on numbers")->capture_default_str();
  koopctl::app::PlotArgs plot;
  auto* plt = app.add_subcommand("plot", "Draw the paper's figures (gnuplot) from a simulate report");
  plt->add_option("report", plot.report, "Report file (report.json)")->required();
  plt->add_option("--out", plot.out, "Output folder: <figure>.png, <figure>.gp, figures.md")->required();
  koopctl::app::TuneArgs tune;
  long tune_budget = 0;
  std::string tune_seed;  // read by koopctl::ParseSeed: CLI11 would wrap -1 and 2^64 into range
  auto* tun = app.add_subcommand("tune", "Tune a controller's gains with NLopt; write tune.json and the tuned problem");
  tun->add_option("problem", tune.problem, "Problem file (JSON) with a tuning block")->required();
  tun->add_option("--controller", tune.controller, "The controller to tune")->required();
  auto* tune_budget_opt = tun->add_option("--budget", tune_budget, "Maximum objective evaluations")->check(CLI::Range(1L, 100000000L));
  auto* tune_seed_opt = tun->add_option("--seed", tune_seed, "Seed of the stochastic algorithms (nlopt::srand)");
  int tune_threads = 0;
  auto* tune_threads_opt = tun->add_option("--threads", tune_threads, "Worker threads (default: the core count; results are identical for every count)")->check(CLI::Range(1, 4096));
  tun->add_flag("--quiet", tune.quiet, "No progress line on the terminal");
  tun->add_option("--set", tune.overrides, "Override a problem key: path=value (value as JSON)");
  tun->add_option("--out", tune.out, "Output folder")->required();

  koopctl::app::SweepArgs sweep;
  std::string sweep_controllers, sweep_seed;
  long sweep_scenarios = 0;
  int sweep_threads = 0;
  auto* swp = app.add_subcommand("sweep", "Monte Carlo robustness study: controllers x sampled scenarios (MPI-distributed under mpirun)");
  swp->add_option("problem", sweep.problem, "Problem file (JSON) with a scenarios block")->required();
  swp->add_option("--controllers", sweep_controllers, "Comma-separated controllers (default: all)");
  auto* sweep_scenarios_opt = swp->add_option("--scenarios", sweep_scenarios, "Scenarios drawn (replaces scenarios.sample.count)")->check(CLI::Range(1L, 100000L));
  auto* sweep_seed_opt = swp->add_option("--seed", sweep_seed, "Seed of the draws (replaces scenarios.sample.seed)");
  auto* sweep_threads_opt = swp->add_option("--threads", sweep_threads, "Worker threads per process (default: the core count; results are identical for every count)")->check(CLI::Range(1, 4096));
  swp->add_flag("--quiet", sweep.quiet, "No progress on stderr");
  swp->add_option("--set", sweep.overrides, "Override a problem key: path=value (value as JSON)");
  swp->add_option("--out", sweep.out, "Output folder")->required();

  std::string schema_kind;
  bool schema_markdown = false;
  auto* sch = app.add_subcommand("schema", "Print the JSON Schema (draft 2020-12) of an input kind");
  std::string kinds;
  for (const auto& k : koopctl::app::SchemaKinds()) kinds += (kinds.empty() ? "" : " | ") + k;
  sch->add_option("kind", schema_kind, kinds)->required();
  sch->add_flag("--markdown", schema_markdown, "Print the key reference (Markdown) instead");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (!koopctl::dist::IsRoot()) return e.get_exit_code() == 0 ? 0 : 2;  // rank 0 says it
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // CLI11 quotes the argument it refuses, whatever its length.
    std::cerr << "koopctl: " << koopctl::BoundMessage(std::string(e.what()) + " (see koopctl --help)") << "\n";
    return 2;
  }
  // Under mpirun sweep, identify, validate, tune and select are distributed; every other verb runs on
  // rank 0 alone.
  if (!*swp && !*idf && !*val && !*tun && !*sel && !koopctl::dist::IsRoot()) return 0;
  try {
    if (*swp) {
      failed_alone = true;  // until the sweep returns: a failure outside its checked regions
      sweep.controllers = SplitCommas(sweep_controllers);
      if (*sweep_scenarios_opt) sweep.scenarios = sweep_scenarios;
      koopctl::dist::Checked([&] {
        if (*sweep_seed_opt) sweep.seed = koopctl::ParseSeed(sweep_seed, "--seed");
      });
      if (*sweep_threads_opt) sweep.threads = sweep_threads;
      const koopctl::Json summary = koopctl::app::Sweep(sweep);
      failed_alone = false;
      if (koopctl::dist::IsRoot()) {
        std::cout << "koopctl sweep: " << summary["scenario_count"] << " scenarios x " << summary["controllers"].size()
                  << " controllers -> " << (sweep.out / "summary.json").string() << "\n";
      }
    } else if (*sim) {
      simulate.controllers = SplitCommas(controllers);
      PrintWarnings(koopctl::app::Simulate(simulate));
    } else if (*col) {
      koopctl::app::Collect(collect);
    } else if (*idf) {
      failed_alone = true;  // as sweep: until the distributed identify returns
      if (!identify_quiet) identify.log = &std::cerr;
      if (*identify_threads_opt) identify.threads = identify_threads;
      koopctl::app::Identify(identify);
      failed_alone = false;
    } else if (*val) {
      validate.horizons = koopctl::koopman::ParseHorizons(horizons);
      koopctl::app::Validate(validate);
    } else if (*sel) {
      if (!select_quiet && koopctl::dist::IsRoot()) select.log = &std::cerr;
      failed_alone = true;  // until the selection returns, as for sweep
      koopctl::app::Select(select);
      failed_alone = false;
    } else if (*rep) {
      koopctl::app::Reproduce(reproduce);
    } else if (*sch) {
      std::cout << (schema_markdown ? koopctl::app::SchemaMarkdown(schema_kind)
                                    : koopctl::app::Schema(schema_kind).dump(2) + "\n");
    } else if (*plt) {
      koopctl::app::Plot(plot);
    } else if (*tun) {
      if (*tune_budget_opt) tune.budget = tune_budget;
      koopctl::dist::Checked([&] {
        if (*tune_seed_opt) tune.seed = koopctl::ParseSeed(tune_seed, "--seed");
      });
      if (*tune_threads_opt) tune.threads = tune_threads;
      failed_alone = true;  // until the tuning returns, as for sweep
      const auto result = koopctl::app::Tune(tune);
      failed_alone = false;
      if (!koopctl::dist::IsRoot()) return 0;
      PrintWarnings(result);
      std::cout << "koopctl tune: " << result["status"].get<std::string>() << " after " << result["evaluations"]
                << " evaluations, cost " << result["initial"]["cost"] << " -> " << result["best"]["cost"]
                << (result["feasible"].get<bool>() ? "" : " (infeasible: no point met the constraints)") << "\n";
    }
  } catch (const koopctl::dist::Failure& e) {
    // Every rank holds the same failure; one says it.
    failed_alone = false;
    if (koopctl::dist::IsRoot()) std::cerr << e.what() << "\n";
    return e.status();
  } catch (const koopctl::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const koopctl::RunError& e) {
    std::cerr << koopctl::BoundMessage(e.what()) << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "koopctl: " << koopctl::BoundMessage(e.what()) << "\n";
    return 1;
  }
  return 0;
}

int main(int argc, char** argv) {
  koopctl::FixEigenBlocking();  // the same bits on any CPU (core/resources.hpp)
  const koopctl::dist::Session session(&argc, &argv);
  const int status = Main(argc, argv);
  // A rank that fails alone outside a checked region (dist::Checked) ends every rank: the others
  // may be waiting for it in a collective.
  if (status != 0 && failed_alone && koopctl::dist::Size() > 1) koopctl::dist::Abort(status);
  return status;
}
