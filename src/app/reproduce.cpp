#include "koopctl/app/reproduce.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <sstream>

#include "koopctl/app/claims.hpp"
#include "koopctl/app/commands.hpp"
#include "koopctl/app/plot.hpp"
#include "koopctl/app/reproduce_figures.hpp"
#include "koopctl/app/reproduce_steps.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/io/output.hpp"
#include "koopctl/koopman/config.hpp"
#include "koopctl/version.hpp"

namespace koopctl::app {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kPaperControllers{"pid", "fosmc", "kfosmc", "kfosmc_model_space"};
const std::vector<std::string> kLaws{"corrected", "shortcut", "paper"};

// The reproduction's inputs, every one of them read and validated before anything is run.
struct Inputs {
  fs::path problem, out, mismatch, collect, identify;
  fs::path mpc, mismatch_mpc;  // beside the problem: the MPC blocks of the beyond-the-paper section
  std::string pid_other_output;  // the reading of eq. (6) the problem's PID does not use
};

fs::path Beside(const fs::path& problem, const fs::path& given, const char* name) {
  return given.empty() ? problem.parent_path() / name : given;
}

// `file` must have section.<name> for each name; `why` says who needs them.
void RequireBlocks(const fs::path& file, const std::string& section, const std::vector<std::string>& names,
                   const std::string& why) {
  const Json json = ReadJsonFile(file);
  for (const auto& name : names) {
    KOOPCTL_THROW_UNLESS(json.contains(section) && json[section].is_object() && json[section].contains(name),
                         file.string() << ": " << section << "." << name << ": missing; " << why);
  }
}

std::string NeedsAll(const std::vector<std::string>& names) {
  std::string all;
  for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
  return "reproduce needs " + all;
}

// Step 1: reads and validates every input file (InputError, exit 2; nothing is written).
Inputs CheckInputs(const ReproduceArgs& args) {
  Inputs in{args.problem, args.out, Beside(args.problem, args.mismatch, "payload_mismatch.json"),
            Beside(args.problem, args.collect, "arm_collect.json"),
            Beside(args.problem, args.identify, "arm_identify.json"), Beside(args.problem, {}, "mpc_2dof.json"),
            Beside(args.problem, {}, "payload_mismatch_mpc.json"), "acceleration"};
  KOOPCTL_THROW_UNLESS(!fs::exists(in.out) || fs::is_directory(in.out),
                       in.out.string() << ": --out exists and is not a folder");
  if (!args.compare.empty()) {
    KOOPCTL_THROW_UNLESS(fs::is_directory(args.compare),
                         args.compare.string() << ": --compare: expected the folder of a committed reproduction");
    KOOPCTL_THROW_UNLESS(fs::weakly_canonical(args.compare) != fs::weakly_canonical(in.out),
                         args.compare.string() << ": --compare is the --out folder; regenerate into another one");
    const Tolerance& t = args.tolerance;
    KOOPCTL_THROW_UNLESS(t.rtol >= 0 && t.atol >= 0 && std::isfinite(t.rtol) && std::isfinite(t.atol),
                         "--rtol, --atol: expected finite tolerances >= 0");
  }
  io::GuardOutputs({in.problem, in.mismatch, in.collect, in.identify, in.mpc, in.mismatch_mpc}, {in.out});
  RequireBlocks(in.problem, "controllers", kPaperControllers, NeedsAll(kPaperControllers));
  RequireBlocks(in.problem, "tuning", kTunedControllers, "the tuning study tunes pid, fosmc and kfosmc by their "
                                                         "tuning blocks");
  io::LoadOptions load;
  load.only = {"pid", "fosmc", "kfosmc_model_space"};  // kfosmc's inline recipe is checked as it runs, below
  const io::Problem paper = io::LoadProblem(in.problem, {}, load);
  io::GuardOutputs(io::ProblemFiles(paper), {in.out});
  if (paper.json["controllers"]["pid"].value("output", "torque") == "acceleration") in.pid_other_output = "torque";
  RequireBlocks(in.mismatch, "controllers", {"fosmc", "kfosmc"}, NeedsAll({"fosmc", "kfosmc"}));
  load.only = {"fosmc"};
  io::LoadProblem(in.mismatch, {}, load);
  io::LoadOptions data_only;
  data_only.build_controllers = false;
  const io::Problem collect = io::LoadProblem(in.collect, {}, data_only);
  KOOPCTL_THROW_UNLESS(collect.json.contains("collect"), in.collect.string() << ": collect: missing; the "
                                                                                "identification study needs a collect block");
  koopman::IdentifyConfig::FromJson(ReadJsonFile(in.identify), in.identify.string());
  CheckMpcInputs(in.mpc, in.mismatch_mpc);  // last: the paper's own inputs are reported first
  return in;
}

const Json& FindRun(const Json& runs, const std::string& name) {
  for (const auto& r : runs) {
    if (r["name"] == name) return r;
  }
  throw LogicError("reproduce: no run named " + name);
}

// Step 3: the three sliding laws side by side on the paper's problem (laws/report.json, laws/*.csv).
Json CompareLaws(const Inputs& in, io::OutputSet& out) {
  Json report = {{"command", "reproduce"}, {"runs", Json::array()}};
  for (const auto& law : kLaws) {
    RunOutcome run = RunVariant(in.problem, "fosmc", {"controllers.fosmc.variant=" + law});
    const std::string name = "fosmc_" + law + "_law";
    run.summary["name"] = name;
    run.summary["trajectory"] = name + ".csv";
    out.Add(in.out / "laws" / (name + ".csv"), std::move(run.trajectory));
    report["runs"].push_back(std::move(run.summary));
  }
  out.AddJson(in.out / "laws" / "report.json", report);
  return report;
}

// Step 4: where the paper is silent or the sampled law has a price.
Json RunVariants(const Inputs& in) {
  const std::string form = "controllers.fosmc.fractional.form=";
  Json v = Json::object();
  v["pid_" + in.pid_other_output + "_output"] =
      RunVariant(in.problem, "pid", {"controllers.pid.output=" + in.pid_other_output}).summary;
  v["fosmc_rl_everywhere"] = RunVariant(in.problem, "fosmc", {form + "rl"}).summary;
  v["fosmc_caputo_everywhere"] = RunVariant(in.problem, "fosmc", {form + "caputo"}).summary;
  v["fosmc_torque_limit_50"] = RunVariant(in.problem, "fosmc", {"plant.torque_limit=50"}).summary;
  v["fosmc_1ms"] = RunVariant(in.problem, "fosmc", {"simulation.control_period=1e-3"}).summary;
  return v;
}

double MaxSurface(const Json& run) {
  const Json& m = run["metrics"];
  if (run["status"] != "ok" || !m.contains("max_abs_surface")) return std::numeric_limits<double>::infinity();
  return std::max(m["max_abs_surface"][0].get<double>(), m["max_abs_surface"][1].get<double>());
}

// Step 10: the claims, from the numbers.
std::vector<Claim> ComputeClaims(const Inputs& in, const Reproduction& s) {
  const Json& runs = s.report["runs"];
  const auto numbers = [&](const std::string& name) { return RunNumbers::From(FindRun(runs, name)); };
  const RunNumbers pid = numbers("pid"), fosmc = numbers("fosmc"), kfosmc = numbers("kfosmc"),
                   model = numbers("kfosmc_model_space");
  const Json& laws = s.laws["runs"];
  return {PidError4s(pid, RunNumbers::From(s.variants["pid_" + in.pid_other_output + "_output"])),
          KfosmcZeroError(kfosmc, model),
          FosmcOscillation(pid, fosmc, kfosmc, model),
          KfosmcEffort(pid, fosmc, kfosmc, model),
          CoriolisEnergy(s.energy.drift_paper, s.energy.drift_lagrange),
          FosmcSampling(s.boundary.stable_period, s.boundary.diverged_period),
          FosmcSliding(MaxSurface(FindRun(runs, "fosmc")), MaxSurface(FindRun(laws, "fosmc_shortcut_law")),
                       MaxSurface(FindRun(laws, "fosmc_paper_law")))};
}

// Step 11: the figures, from the files committed in step 9 (figures/, with one figures.md).
Json DrawFigures(const Inputs& in, const Json& tuning) {
  std::vector<std::string> feasible, never_feasible;  // the tuned point is the best feasible one, if any
  for (const auto& name : kTunedControllers) {
    (tuning["controllers"][name]["tuned"]["feasible"].get<bool>() ? feasible : never_feasible).push_back(name);
  }
  const fs::path dir = in.out / "figures";
  std::vector<std::string> paper;
  for (const char* kind : {"tracking_q", "error_q", "velocity_dq", "torque_tau"}) {
    for (const char* j : {"1", "2"}) paper.push_back(std::string(kind) + j);
  }
  Json all = Json::array();
  const auto add = [&](const Json& summary) {
    for (const auto& f : summary["figures"]) all.push_back(f);
  };
  add(Plot({in.out / "report.json", dir, paper, "", false}));
  add(Plot({in.out / "laws" / "report.json", dir, {"surface_s1", "surface_s2"}, "", false}));
  add(Plot({in.out / "mismatch" / "report.json", dir, {"tracking_q1", "tracking_q2", "error_q1", "error_q2"},
            "mismatch_", false}));
  add(RenderFigures(dir, {EnergyFigure("../energy.csv"),
                          EigenvalueFigure("../identification/eigenvalues_dmd.csv",
                                           "../identification/eigenvalues_edmdc.csv"),
                          PredictionFigure("../identification/prediction.csv"),
                          ConvergenceFigure("../tuning/convergence.csv", feasible, never_feasible)}));
  return all;
}

std::string FiguresIndex(const Json& figures) {
  std::ostringstream md;
  md << "# Figures\n\nWritten by `koopctl reproduce`. Each figure has its gnuplot script beside it; re-run one "
        "from this folder with `gnuplot NAME.gp`.\n\n";
  for (const auto& f : figures) {
    md << "- [" << f["png"].get<std::string>() << "](" << f["png"].get<std::string>() << ") ([script]("
       << f["script"].get<std::string>() << ")): " << f["caption"].get<std::string>() << "\n";
  }
  return md.str();
}

// 13. The regenerated tree against the committed one.
void CompareWithCommitted(const ReproduceArgs& args) {
  const TreeComparison c = CompareTrees(args.compare, args.out, args.tolerance);
  const std::string summary = args.out.string() + " against " + args.compare.string() + ": " +
                              Summary(c, args.tolerance);
  std::cout << "\n## Compared with " << args.compare.string() << "\n\n" << summary << "\n";
  for (const std::string& d : c.differences) std::cout << "- " << d << "\n";
  if (!c.ok()) throw RunError("reproduce --compare: " + summary + " (first: " + c.differences.front() + ")");
}

}  // namespace

Json Reproduce(const ReproduceArgs& args) {
  const Inputs in = CheckInputs(args);  // 1. nothing is written before every input has been read
  io::OutputSet data;
  Reproduction r;
  r.problem = in.problem;
  r.pid_other_output = in.pid_other_output;
  r.report = SimulateInto({in.problem, kPaperControllers, {}, in.out, nullptr}, data);  // 2. the paper's runs
  r.laws = CompareLaws(in, data);                                              // 3.
  r.variants = RunVariants(in);                                                // 4.
  r.boundary = BisectStability(in.problem, "fosmc");                           // 5.
  r.energy = StudyEnergy();                                                    // 6.
  data.Add(in.out / "energy.csv", r.energy.csv);
  r.identification = StudyIdentification(in.collect, in.identify, in.out / "identification", data);  // 7.
  r.mismatch = SimulateInto({in.mismatch, {}, {}, in.out / "mismatch", nullptr}, data);               // 8.
  r.tuning = StudyTuning(in.problem, args.tuning_budget, in.out / "tuning", data);                    // 9.
  r.beyond = StudyBeyond({in.problem, in.mpc, in.mismatch, in.mismatch_mpc}, r.tuning, r.mismatch,  // 9b.
                         in.out / "beyond", data);
  r.claims = ComputeClaims(in, r);  // 10.
  data.Commit();
  r.figures = DrawFigures(in, r.tuning);  // 11.

  const Json out = ReproductionJson(r);  // 12. the summary, written last
  const std::string md = ClaimsMarkdown(r);
  io::OutputSet summary;
  summary.AddJson(in.out / "reproduction.json", out);
  summary.Add(in.out / "claims.md", md);
  summary.Add(in.out / "figures" / "figures.md", FiguresIndex(r.figures));
  summary.Commit();
  std::cout << md;
  if (!args.compare.empty()) CompareWithCommitted(args);  // 13.
  return out;
}

}  // namespace koopctl::app
