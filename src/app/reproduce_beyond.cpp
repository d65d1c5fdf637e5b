// The reproduction's "beyond the paper" section (issue 21): Koopman MPC, which the paper does not
// have, beside the controllers the reproduction already ran and tuned, under the same task and cost.
// Its verdicts are computed from the numbers, like the paper's claims (claims.cpp), and are kept
// apart from them: reproduction.json's "beyond_the_paper", claims.md's "Beyond the paper".

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "koopctl/app/reproduce_steps.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/tune/cost.hpp"

namespace koopctl::app {
namespace {

namespace fs = std::filesystem;

std::string BeyondNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

// The koopman_mpc block of `file` (checked by CheckMpcInputs before anything runs).
Json MpcBlock(const fs::path& file) { return ReadJsonFile(file)["controllers"]["koopman_mpc"]; }

// The tuning blocks' `set` overrides (the 50 N·m limit), the same for every tuned controller.
std::vector<std::string> TuningSet(const fs::path& problem) {
  const Json json = ReadJsonFile(problem);
  std::vector<std::string> set;
  for (size_t i = 0; i < kTunedControllers.size(); ++i) {
    const std::string& name = kTunedControllers[i];
    const auto mine = json["tuning"][name].value("set", std::vector<std::string>{});
    if (i == 0) set = mine;
    KOOPCTL_THROW_UNLESS(mine == set, problem.string() << ": tuning." << name << ".set: differs from tuning."
                                                       << kTunedControllers[0]
                                                       << ".set; the MPC comparison runs under one set");
  }
  return set;
}

// One koopman_mpc run, `block` placed into `problem` under `overrides`. Stages the run's report
// (without its wall times, so that the bytes repeat), trajectory and identified model under `dir`
// (not the collected data: the recipe regenerates it). Returns the run's summary.
Json RunMpc(const fs::path& problem, const Json& block, std::vector<std::string> overrides, const fs::path& dir,
            io::OutputSet& out) {
  overrides.push_back("controllers.koopman_mpc=" + block.dump());
  io::OutputSet staged;
  Json report = SimulateInto({problem, {"koopman_mpc"}, overrides, dir, nullptr}, staged);
  Json& run = report["runs"][0];
  run["controller"].erase("timing");
  for (const auto& [path, content] : staged.files()) {
    const std::string name = path.filename().string();
    if (name == "koopman_mpc.csv" || name == "koopman_mpc_model.json") out.Add(path, content);
  }
  out.AddJson(dir / "report.json", report);
  return run;
}

std::vector<double> JointPair(const Json& v) { return {v[0].get<double>(), v[1].get<double>()}; }

// The torque limit per joint from the effective problem (a number, or one per joint).
std::vector<double> TorqueLimit(const Json& plant, size_t joints) {
  const Json& l = plant["torque_limit"];
  KOOPCTL_DEMAND(!l.is_null());
  std::vector<double> out;
  for (size_t j = 0; j < joints; ++j) out.push_back(l.is_array() ? l[j].get<double>() : l.get<double>());
  return out;
}

// A Markdown table cell: "|" escaped (max |τ|).
std::string BeyondCell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string BeyondJoints(const Json& v, const char* format = "%.4g") {
  std::string out;
  for (const auto& x : v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, format, x.get<double>());
    out += (out.empty() ? "" : ", ") + std::string(buffer);
  }
  return out;
}

}  // namespace

std::string BeyondMarkdown(const Json& beyond) {
  std::ostringstream md;
  const Json& paper = beyond["paper_task"];
  md << "\n## Beyond the paper: Koopman MPC (issue 21)\n\n"
     << "Not a claim of the paper, and not among the claims above: linear MPC in the lifted space of a Koopman "
        "model (Korda & Mezić 2018), beside the controllers the reproduction already ran. Its weights and model "
        "recipe are `" << beyond["weights"]["paper_task"].get<std::string>() << "` (not tuned here) and `"
     << beyond["weights"]["payload_mismatch"].get<std::string>()
     << "`; each model is identified by that recipe on the arm it controls. The verdicts are computed from the "
        "numbers below (src/app/reproduce_beyond.cpp). Files in `beyond/`.\n\n"
     << "| id | beyond the paper | criterion | holds | verdict |\n| --- | --- | --- | --- | --- |\n";
  for (const auto& c : beyond["claims"]) {
    md << "| " << c["id"].get<std::string>() << " | " << BeyondCell(c["claim"].get<std::string>()) << " | "
       << BeyondCell(c["criterion"].get<std::string>()) << " | " << (c["holds"].get<bool>() ? "yes" : "no") << " | "
       << BeyondCell(c["verdict"].get<std::string>()) << " |\n";
  }
  md << "\nThe paper's task under the tuning blocks' set";
  for (const auto& s : paper["set"]) md << " `" << s.get<std::string>() << "`";
  md << " (20 s; the tuned rows are the tuning study's best points, `tuning/<controller>/tune.json`):\n\n"
     << "| controller | cost | saturation time 1, 2 [s] | peak commanded \\|τ\\| 1, 2 [N·m] |\n| --- | --- | --- | --- |\n";
  for (const auto& [name, row] : paper["controllers"].items()) {
    md << "| " << (name == "koopman_mpc" ? "koopman_mpc" : name + " (tuned)") << " | "
       << BeyondNumber(row["cost"].get<double>()) << " | " << BeyondJoints(row["saturation_time"], "%.2g") << " | "
       << BeyondJoints(row["max_abs_commanded_torque"]) << " |\n";
  }
  const Json& mismatch = beyond["payload_mismatch"];
  md << "\nThe mismatch problem (`" << mismatch["problem"].get<std::string>()
     << "`; FOSMC on the paper's nominal model, from the mismatch runs above):\n\n"
     << "| controller | RMSE joint 1, 2 [rad] | max \\|e\\| joint 1, 2 [rad] |\n| --- | --- | --- |\n";
  for (const char* name : {"fosmc", "koopman_mpc"}) {
    md << "| " << name << " | " << BeyondJoints(mismatch[name]["rmse"]) << " | "
       << BeyondJoints(mismatch[name]["max_abs_error"]) << " |\n";
  }
  return md.str();
}

Claim MpcWithinLimit(const std::vector<double>& limit, const std::vector<double>& saturation_time,
                     const std::vector<double>& max_commanded) {
  KOOPCTL_DEMAND(limit.size() == saturation_time.size() && limit.size() == max_commanded.size());
  Claim c;
  c.id = "mpc_within_limit";
  c.claim = "Koopman MPC honours the actuator limit by construction: it never commands more than the arm takes";
  c.criterion = "on the paper's task under the tuning blocks' torque limit, the MPC's saturation time is 0 on every "
                "joint and its largest commanded |τ_j| is at most the limit";
  c.holds = true;
  std::string joints;
  for (size_t j = 0; j < limit.size(); ++j) {
    c.holds = c.holds && saturation_time[j] == 0 && max_commanded[j] <= limit[j];
    joints += (j ? "; " : "") + std::string("joint ") + std::to_string(j + 1) + ": max |τ| " + BeyondNumber(max_commanded[j]) +
              " of " + BeyondNumber(limit[j]) + " N·m, saturated " + BeyondNumber(saturation_time[j]) + " s";
  }
  c.measured = {{"limit", limit}, {"saturation_time", saturation_time}, {"max_abs_commanded_torque", max_commanded}};
  c.verdict = std::string(c.holds ? "holds" : "does not hold") + ": " + joints;
  return c;
}

Claim MpcCost(double mpc, const std::vector<std::pair<std::string, double>>& tuned) {
  KOOPCTL_DEMAND(!tuned.empty());
  Claim c;
  c.id = "mpc_cost";
  c.claim = "Koopman MPC tracks the paper's task at a lower cost than the tuned PID, FOSMC and KFOSMC";
  c.criterion = "under the problem's cost (the tuning study's, on the same run and limit), the MPC's cost is at "
                "most the lowest tuned cost; its weights are not tuned here";
  auto best = tuned.front();
  Json costs = Json::object();
  std::string list;
  for (const auto& [name, cost] : tuned) {
    costs[name] = cost;
    if (cost < best.second) best = {name, cost};
    list += (list.empty() ? "" : ", ") + name + " " + BeyondNumber(cost);
  }
  c.measured = {{"koopman_mpc", mpc}, {"tuned", costs}};
  c.holds = mpc <= best.second;
  c.verdict = std::string(c.holds ? "holds" : "does not hold") + ": MPC " + BeyondNumber(mpc) + " against the tuned " + list +
              " (lowest: " + best.first + ")";
  return c;
}

Claim MpcMismatch(double mpc_rmse_q1, double fosmc_rmse_q1) {
  Claim c;
  c.id = "mpc_payload_mismatch";
  c.claim = "With its model identified from data on the true arm, Koopman MPC tracks the mismatched arm at least as "
            "well as FOSMC on the nominal model";
  c.criterion = "on the mismatch problem, the MPC's joint-1 RMSE is at most FOSMC's";
  c.measured = {{"koopman_mpc_rmse_q1", mpc_rmse_q1}, {"fosmc_rmse_q1", fosmc_rmse_q1}};
  c.holds = mpc_rmse_q1 <= fosmc_rmse_q1;
  c.verdict = std::string(c.holds ? "holds" : "does not hold") + ": joint-1 RMSE MPC " + BeyondNumber(mpc_rmse_q1) +
              " rad, FOSMC " + BeyondNumber(fosmc_rmse_q1) + " rad";
  return c;
}

void CheckMpcInputs(const fs::path& mpc_problem, const fs::path& mismatch_mpc_problem) {
  for (const fs::path& file : {mpc_problem, mismatch_mpc_problem}) {
    const Json json = ReadJsonFile(file);
    KOOPCTL_THROW_UNLESS(json.contains("controllers") && json["controllers"].is_object() &&
                             json["controllers"].contains("koopman_mpc") &&
                             json["controllers"]["koopman_mpc"].is_object(),
                         file.string() << ": controllers.koopman_mpc: missing; the beyond-the-paper section needs it");
  }
}

Json StudyBeyond(const BeyondInputs& in, const Json& tuning, const Json& mismatch, const fs::path& dir,
                 io::OutputSet& out) {
  const std::string folder = dir.filename().generic_string();
  // The paper's task under the tuning blocks' limit: the run the tuned controllers were scored on.
  const std::vector<std::string> set = TuningSet(in.paper);
  const Json paper_run = RunMpc(in.paper, MpcBlock(in.mpc), set, dir / "paper_task", out);
  const Json paper_problem = io::ReadProblemJson(in.paper, set);
  const Json& m = paper_run["metrics"];
  const std::vector<double> limit = TorqueLimit(paper_problem["plant"], 2);
  ConfigNode cost_node(tuning["cost"], "the tuning study's cost", "cost");
  const tune::CostTerms cost = tune::EvaluateRunCost(tune::CostOptions::FromConfig(cost_node), paper_run,
                                                     paper_problem["simulation"]["t_final"].get<double>());
  std::vector<std::pair<std::string, double>> tuned;
  Json rows = Json::object();
  for (const auto& name : kTunedControllers) {
    const Json& t = tuning["controllers"][name]["tuned"];
    tuned.emplace_back(name, t["cost"].get<double>());
    rows[name] = {{"cost", t["cost"]},
                  {"feasible", t["feasible"]},
                  {"saturation_time", t["saturation_time"]},
                  {"max_abs_commanded_torque", t["max_abs_commanded_torque"]},
                  {"source", "tuning/" + name + "/tune.json (best)"}};
  }
  rows["koopman_mpc"] = {{"cost", cost.cost},
                         {"cost_terms", cost.ToJson()},
                         {"status", paper_run["status"]},
                         {"saturation_time", m["saturation_time"]},
                         {"max_abs_commanded_torque", m["max_abs_commanded_torque"]},
                         {"rmse", m["rmse"]},
                         {"solver", paper_run["controller"]},
                         {"source", folder + "/paper_task/report.json"}};

  // The mismatch problem: the true arm, the MPC's model identified on it by the block's recipe.
  const Json mismatch_run = RunMpc(in.mismatch, MpcBlock(in.mismatch_mpc), {}, dir / "payload_mismatch", out);
  const Json* fosmc = nullptr;
  for (const auto& r : mismatch["runs"]) {
    if (r["name"] == "fosmc") fosmc = &r;
  }
  KOOPCTL_DEMAND(fosmc != nullptr);
  const double mpc_rmse = mismatch_run["metrics"]["rmse"][0].get<double>();
  const double fosmc_rmse = (*fosmc)["metrics"]["rmse"][0].get<double>();

  std::vector<Claim> claims{MpcWithinLimit(limit, JointPair(m["saturation_time"]), JointPair(m["max_abs_commanded_torque"])),
                            MpcCost(cost.cost, tuned), MpcMismatch(mpc_rmse, fosmc_rmse)};
  Json claims_json = Json::array();
  for (const auto& c : claims) claims_json.push_back(c.ToJson());
  return {{"claims", claims_json},
          {"weights", {{"paper_task", in.mpc.string() + ": controllers.koopman_mpc"},
                       {"payload_mismatch", in.mismatch_mpc.string() + ": controllers.koopman_mpc"}}},
          {"paper_task", {{"problem", in.paper.string()}, {"set", set}, {"torque_limit", limit},
                          {"controllers", rows}}},
          {"payload_mismatch",
           {{"problem", in.mismatch.string()},
            {"koopman_mpc", {{"status", mismatch_run["status"]}, {"rmse", mismatch_run["metrics"]["rmse"]},
                             {"max_abs_error", mismatch_run["metrics"]["max_abs_error"]},
                             {"solver", mismatch_run["controller"]},
                             {"source", folder + "/payload_mismatch/report.json"}}},
            {"fosmc", {{"rmse", (*fosmc)["metrics"]["rmse"]}, {"max_abs_error", (*fosmc)["metrics"]["max_abs_error"]},
                       {"source", "mismatch/report.json"}}}}}};
}

}  // namespace koopctl::app
