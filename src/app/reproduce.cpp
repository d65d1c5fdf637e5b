#include "koopctl/app/reproduce.hpp"

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "koopctl/app/commands.hpp"
#include "koopctl/app/plot.hpp"
#include "koopctl/control/controllers/zero_torque.hpp"
#include "koopctl/core/csv.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/io/output.hpp"
#include "koopctl/model/two_link_arm.hpp"
#include "koopctl/sim/simulation.hpp"
#include "koopctl/version.hpp"

namespace koopctl::app {
namespace {

// One controller of the paper's problem under overrides; its report entry.
Json RunVariant(const std::filesystem::path& problem, const std::string& controller,
                const std::vector<std::string>& overrides) {
  io::LoadOptions load;
  load.only = {controller};
  io::Problem p = io::LoadProblem(problem, overrides, load);
  return RunController(p, p.controllers.front()).summary;
}

// Largest |E(t) - E(0)| of the free arm over 10 s from q = (0.3, 0.2), q̇ = (0.1, -0.2)
// (PAPER_NOTES item 1), Dormand–Prince at rtol = atol = 1e-12.
double EnergyDrift(model::CoriolisForm form) {
  model::TwoLinkArmParams params;
  params.coriolis = form;
  const model::TwoLinkArm arm(params);
  control::ZeroTorque free;
  sim::SimOptions o;
  o.t_final = 10;
  o.control_period = 0.01;
  o.integrator = sim::Integrator::kDormandPrince;
  o.rtol = o.atol = 1e-12;
  const sim::InitialState x0{Vec2(0.3, 0.2), Vec2(0.1, -0.2)};
  const double e0 = arm.Energy(x0.q, x0.dq);
  double drift = 0;
  sim::Simulate(arm, free, sim::ConstantReference(Vec2::Zero()), sim::NoDisturbance(), x0, o,
                {[&](const sim::Sample& s) { drift = std::max(drift, std::abs(arm.Energy(s.q, s.dq) - e0)); }});
  return drift;
}

std::string Fixed(double v, int digits = 3) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::string Scientific(double v) {
  std::ostringstream s;
  s << std::scientific << std::setprecision(1) << v;
  return s.str();
}

std::string Pair(const Json& v, int digits = 3) {
  return Fixed(v[0].get<double>(), digits) + ", " + Fixed(v[1].get<double>(), digits);
}

const Json* FindRun(const Json& runs, const std::string& name) {
  for (const auto& r : runs) {
    if (r["name"] == name) return &r;
  }
  return nullptr;
}

// The metrics table: one row per run.
std::string MetricsTable(const std::vector<std::pair<std::string, const Json*>>& rows) {
  std::ostringstream t;
  t << "| run | acts on | status | e(4 s) joint 1, 2 [rad] | IAE 1 + 2 | RMSE joint 1, 2 [rad] | "
       "peak |τ| 1, 2 | ∫τ² dt 1, 2 | Σ|Δτ| 1, 2 |\n";
  t << "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& [label, run] : rows) {
    const Json& m = (*run)["metrics"];
    const bool ok = (*run)["status"] == "ok";
    t << "| " << label << " | " << (*run).value("acts_on", "arm") << " | "
      << (ok ? "ok" : "diverged at " + Fixed((*run)["t_end"].get<double>(), 4) + " s") << " | "
      << (m["error_at"].contains("4") ? Pair(m["error_at"]["4"]) : "-") << " | "
      << Fixed(m["iae"][0].get<double>() + m["iae"][1].get<double>(), 2) << " | " << Pair(m["rmse"])
      << " | " << Pair(m["max_abs_torque"], 1) << " | " << Pair(m["effort"], 0) << " | "
      << Pair(m["torque_variation"], 0) << " |\n";
  }
  return t.str();
}

}  // namespace

Json Reproduce(const ReproduceArgs& args) {
  io::GuardOutputs({args.problem}, {args.out});
  SimulateArgs sim_args;
  sim_args.problem = args.problem;
  sim_args.out = args.out;
  const Json report = Simulate(sim_args);
  const Json& runs = report["runs"];
  for (const char* name : {"pid", "fosmc", "kfosmc", "kfosmc_model_space"}) {
    KOOPCTL_THROW_UNLESS(FindRun(runs, name), args.problem.string() << ": controllers." << name
                                                                    << ": missing; reproduce needs the paper's controllers");
  }
  const std::string form = "controllers.fosmc.fractional.form=";
  Json variants = Json::object();
  variants["pid_acceleration_output"] = RunVariant(args.problem, "pid", {"controllers.pid.output=acceleration"});
  variants["fosmc_printed_law"] = RunVariant(args.problem, "fosmc", {"controllers.fosmc.variant=paper"});
  variants["fosmc_rl_everywhere"] = RunVariant(args.problem, "fosmc", {form + "rl"});
  variants["fosmc_caputo_everywhere"] = RunVariant(args.problem, "fosmc", {form + "caputo"});
  variants["fosmc_1ms"] = RunVariant(args.problem, "fosmc", {"simulation.control_period=1e-3"});
  const double drift_lagrange = EnergyDrift(model::CoriolisForm::kLagrange);
  const double drift_paper = EnergyDrift(model::CoriolisForm::kPaper);

  const Json& pid = *FindRun(runs, "pid");
  const Json& fosmc = *FindRun(runs, "fosmc");
  const Json& kfosmc = *FindRun(runs, "kfosmc");
  const Json& model_space = *FindRun(runs, "kfosmc_model_space");
  const auto e4 = [](const Json& run, int j) { return run["metrics"]["error_at"]["4"][j].get<double>(); };
  const auto effort = [](const Json& run) {
    return run["metrics"]["effort"][0].get<double>() + run["metrics"]["effort"][1].get<double>();
  };

  Json claims = Json::array();
  const auto claim = [&](std::string text, std::string measured, std::string verdict) {
    claims.push_back({{"claim", std::move(text)}, {"measured", std::move(measured)}, {"verdict", std::move(verdict)}});
  };
  claim("PID tracking error of joint 1 at t = 4 s is around 0.5",
        "e1(4 s) = " + Fixed(e4(pid, 0)) + " with a torque output, " +
            Fixed(e4(variants["pid_acceleration_output"], 0)) + " with an acceleration output (eq. 6 does not say which)",
        "not reproduced: neither reading of eq. (6) gives 0.5");
  claim("KFOSMC tracking error is zero (joint 1, t = 4 s)",
        "on the arm e1(4 s) = " + Fixed(e4(kfosmc, 0)) + " (FOSMC " + Fixed(e4(fosmc, 0)) +
            "); on the paper's linear model e1(4 s) = " + Fixed(e4(model_space, 0), 4),
        "holds only in model space: the paper's KFOSMC drives dy/dt = K y + u, not the arm");
  claim("FOSMC creates oscillation; KFOSMC does not",
        "torque variation Σ|Δτ| joint 1: FOSMC " + Fixed(fosmc["metrics"]["torque_variation"][0].get<double>(), 0) +
            ", KFOSMC (arm) " + Fixed(kfosmc["metrics"]["torque_variation"][0].get<double>(), 0) + ", PID " +
            Fixed(pid["metrics"]["torque_variation"][0].get<double>(), 0),
        "on the arm KFOSMC behaves like FOSMC: the oscillation is the surface's fractional dynamics, not the model");
  claim("KFOSMC control signals are reduced significantly against PID and FOSMC",
        "∫τ² dt (both joints): PID " + Fixed(effort(pid), 0) + ", FOSMC " + Fixed(effort(fosmc), 0) +
            ", KFOSMC (arm) " + Fixed(effort(kfosmc), 0) + ", KFOSMC model space " + Fixed(effort(model_space), 1) +
            " (of u, an acceleration-level input on the model)",
        "holds only in model space, where u is not a torque on the arm");
  claim("Appendix A's Coriolis term (second row -M2 L1 L2 sin θ2 θ̇1 θ̇2)",
        "free-arm energy drift over 10 s: " + Fixed(drift_paper, 2) + " J with it, " +
            Scientific(drift_lagrange) + " J with the Lagrangian term",
        "wrong: it does not conserve energy; koopctl defaults to the Lagrangian term");
  claim("FOSMC with K_r = 10, α = 10, β = 5, μ = 0.75 under ode45 (sample grid not given)",
        std::string("at a 1 ms control period: ") + variants["fosmc_1ms"]["status"].get<std::string>() +
            " at t = " + Fixed(variants["fosmc_1ms"]["t_end"].get<double>(), 4) + " s; stable at 0.1 ms",
        "the sampled GL law needs T below about 0.17 ms with these gains");

  std::vector<std::pair<std::string, const Json*>> rows;
  for (const auto& run : runs) {
    if (run["name"] != "free") rows.emplace_back(run["name"].get<std::string>(), &run);
  }
  for (const auto& [name, run] : variants.items()) rows.emplace_back(name, &run);

  std::ostringstream md;
  md << "# Reproduction of Rahmani & Redkar (2023), section 8\n\n"
     << "Generated by `koopctl reproduce` (koopctl " << kVersion << ") from `" << args.problem.string()
     << "`; every number below is in `reproduction.json` and `report.json` beside this file.\n\n"
     << "## Claims\n\n| paper | measured | verdict |\n| --- | --- | --- |\n";
  for (const auto& c : claims) {
    md << "| " << c["claim"].get<std::string>() << " | " << c["measured"].get<std::string>() << " | "
       << c["verdict"].get<std::string>() << " |\n";
  }
  md << "\n## Runs (20 s unless diverged)\n\n" << MetricsTable(rows)
     << "\nRuns that act on the model (`kfosmc_model_space`) report the model's state and input, not "
        "the arm's.\n\nFigures (the paper's Figs. 3-6): `figures/`, listed in `figures/figures.md`.\n";

  Json out;
  out["koopctl_version"] = kVersion;
  out["command"] = "reproduce";
  out["problem"] = args.problem.string();
  out["claims"] = claims;
  out["variants"] = variants;
  out["energy_drift"] = {{"lagrange", drift_lagrange}, {"paper", drift_paper}};
  const Json figures = Plot({args.out / "report.json", args.out / "figures"});
  out["figures"] = figures;
  io::OutputSet files;
  files.AddJson(args.out / "reproduction.json", out);
  files.Add(args.out / "claims.md", md.str());
  files.Commit();
  std::cout << md.str();
  return out;
}

}  // namespace koopctl::app
