// `koopctl reproduce` end to end, as a user runs it: what issue 8 says it must show.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include "cli_helpers.hpp"
#include "koopctl/core/config.hpp"
#include "koopctl/core/csv.hpp"

namespace koopctl {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;
using testing::RunCli;
using testing::ScratchDir;
using testing::SourcePath;

using testing::kPaper;

Json ReadJson(const fs::path& path) { return Json::parse(ReadText(path)); }

const Json& ClaimById(const Json& reproduction, const std::string& id) {
  for (const auto& c : reproduction["claims"]) {
    if (c["id"] == id) return c;
  }
  throw std::runtime_error("no claim " + id);
}

// A copy of problems/ with one key of the paper's problem changed (the siblings it reads come along).
fs::path ProblemsCopy(const std::string& name, const std::string& key_path, const Json& value) {
  const fs::path dir = ScratchDir(name);
  fs::copy(SourcePath("problems"), dir / "problems", fs::copy_options::recursive);
  Json problem = ReadJson(dir / "problems" / "paper_2dof.json");
  problem[Json::json_pointer(key_path)] = value;
  std::ofstream(dir / "problems" / "paper_2dof.json") << problem.dump(2);
  return dir / "problems" / "paper_2dof.json";
}

std::string Status(const fs::path& dir, double period) {
  const auto r = RunCli("simulate " + kPaper + " --controllers fosmc --set simulation.control_period=" +
                        FormatDouble(period) + " --out " + dir.string());
  EXPECT_EQ(r.status, 0) << r.err;
  return ReadJson(dir / "report.json")["runs"][0]["status"].get<std::string>();
}

// The tuning study's summary agrees with the tune.json, report.json and convergence.csv it wrote.
void ExpectTuningStudy(const fs::path& dir, const Json& study, long budget) {
  ASSERT_EQ(study["controllers"].size(), 3u);
  const std::string csv = ReadText(dir / "tuning" / "convergence.csv");
  ASSERT_EQ(csv.substr(0, csv.find('\n')), "evaluation,pid,fosmc,kfosmc");
  std::string last_row = csv.substr(0, csv.size() - 1);
  last_row = last_row.substr(last_row.rfind('\n') + 1);
  size_t column = 0;
  for (const auto& [name, c] : study["controllers"].items()) {
    ++column;
    const Json tune = ReadJson(dir / "tuning" / name / "tune.json");
    EXPECT_FALSE(tune.contains("timing")) << name << ": wall times would change the bytes";
    EXPECT_LE(tune["evaluations"].get<long>(), budget) << name;
    EXPECT_EQ(c["tuned"]["cost"], tune["best"]["cost"]) << name;
    EXPECT_EQ(c["paper"]["cost"], tune["initial"]["cost"]) << name;
    // The tuned point meets the constraint (<= 0.02 s of clipping per joint) and is no worse
    // than the paper's gains when those are feasible too (the best feasible point is kept).
    EXPECT_TRUE(c["tuned"]["feasible"].get<bool>()) << name;
    for (int j = 0; j < 2; ++j) EXPECT_LE(c["tuned"]["saturation_time"][j].get<double>(), 0.02) << name;
    if (c["paper"]["feasible"].get<bool>()) {
      EXPECT_LE(c["tuned_over_paper"].get<double>(), 1.0) << name;
    }
    // The nominal tuned run tune wrote has the same clipping as the summary reports.
    const Json report = ReadJson(dir / "tuning" / name / "report.json");
    EXPECT_EQ(report["runs"][0]["metrics"]["saturation_time"], c["tuned"]["saturation_time"]) << name;
    // The convergence curve ends at the tuned cost over the paper's, computed independently from
    // the history (the last row holds each controller's final best).
    std::string cell = last_row;
    for (size_t k = 0; k < column; ++k) cell = cell.substr(cell.find(',') + 1);
    cell = cell.substr(0, cell.find(','));
    ASSERT_FALSE(cell.empty()) << name;
    EXPECT_DOUBLE_EQ(std::stod(cell), c["tuned_over_paper"].get<double>()) << name;
  }
  EXPECT_EQ(study["controllers"]["kfosmc"]["identifications"], 1);
  // Issue 7 must-show 1's thresholds (tuned cost <= 0.7x the paper gains' for pid, <= 0.8x for
  // fosmc), met already at 8 evaluations (measured 0.28x and 0.53x; 0.27x and 0.48x at the
  // problem's budgets of 100 and 80, README).
  EXPECT_LE(study["controllers"]["pid"]["tuned_over_paper"].get<double>(), 0.7);
  EXPECT_LE(study["controllers"]["fosmc"]["tuned_over_paper"].get<double>(), 0.8);
}

// Issue 21's beyond-the-paper section: its verdicts recomputed here from the files the run wrote
// (the MPC's report, the tuning study's tune.json, the mismatch runs), not read from the summary.
void ExpectBeyondStudy(const fs::path& dir, const Json& rep) {
  ASSERT_TRUE(rep.contains("beyond_the_paper"));
  const Json& beyond = rep["beyond_the_paper"];
  std::map<std::string, Json> claims;
  for (const auto& c : beyond["claims"]) claims[c["id"].get<std::string>()] = c;
  ASSERT_EQ(claims.size(), 3u);
  for (const auto& c : rep["claims"]) EXPECT_EQ(claims.count(c["id"].get<std::string>()), 0u) << "kept apart";

  const Json paper = ReadJson(dir / "beyond" / "paper_task" / "report.json");
  ASSERT_EQ(paper["runs"].size(), 1u);
  const Json& run = paper["runs"][0];
  EXPECT_EQ(run["type"], "koopman_mpc");
  EXPECT_FALSE(run["controller"].contains("timing")) << "wall times would change the bytes";
  EXPECT_EQ(paper["problem"]["plant"]["torque_limit"], 50) << "the tuning blocks' limit";
  // Must-show 2: the MPC never commands more than the limit, so it never saturates.
  const Json& m = run["metrics"];
  bool within = true;
  for (int j = 0; j < 2; ++j) {
    EXPECT_EQ(m["saturation_time"][j].get<double>(), 0.0) << j;
    EXPECT_LE(m["max_abs_commanded_torque"][j].get<double>(), 50.0) << j;
    within = within && m["saturation_time"][j].get<double>() == 0 && m["max_abs_commanded_torque"][j].get<double>() <= 50;
  }
  EXPECT_EQ(claims["mpc_within_limit"]["holds"].get<bool>(), within);
  // The cost, recomputed from the run's metrics and the tuning study's cost block; the tuned costs
  // are tune.json's best points (one nominal scenario of weight 1), not tuned again.
  const Json cost_block = ReadJson(dir / "tuning" / "pid" / "tune.json")["cost"];
  ASSERT_EQ(cost_block["tracking"], "ise");
  const double mpc_cost = cost_block["w_tracking"].get<double>() * (m["ise"][0].get<double>() + m["ise"][1].get<double>()) +
                          cost_block["w_effort"].get<double>() * (m["effort"][0].get<double>() + m["effort"][1].get<double>()) +
                          cost_block["w_variation"].get<double>() *
                              (m["torque_variation"][0].get<double>() + m["torque_variation"][1].get<double>());
  const Json& rows = beyond["paper_task"]["controllers"];
  EXPECT_NEAR(rows["koopman_mpc"]["cost"].get<double>(), mpc_cost, 1e-12 * mpc_cost);
  double lowest = std::numeric_limits<double>::infinity();
  for (const char* name : {"pid", "fosmc", "kfosmc"}) {
    const Json tune = ReadJson(dir / "tuning" / name / "tune.json");
    ASSERT_EQ(tune["scenarios"].size(), 1u) << name;
    EXPECT_EQ(rows[name]["cost"], tune["best"]["cost"]) << name;
    EXPECT_EQ(rows[name]["saturation_time"], tune["best"]["scenarios"][0]["saturation_time"]) << name;
    lowest = std::min(lowest, tune["best"]["cost"].get<double>());
  }
  EXPECT_EQ(claims["mpc_cost"]["holds"].get<bool>(), rows["koopman_mpc"]["cost"].get<double>() <= lowest);
  // payload_mismatch: the MPC's run against the reproduction's FOSMC run on the nominal model.
  const Json mismatch = ReadJson(dir / "beyond" / "payload_mismatch" / "report.json");
  const Json fosmc = ReadJson(dir / "mismatch" / "report.json")["runs"][0];
  ASSERT_EQ(fosmc["name"], "fosmc");
  EXPECT_EQ(mismatch["problem"]["plant"], ReadJson(dir / "mismatch" / "report.json")["problem"]["plant"]);
  const double mpc_rmse = mismatch["runs"][0]["metrics"]["rmse"][0].get<double>();
  const double fosmc_rmse = fosmc["metrics"]["rmse"][0].get<double>();
  EXPECT_EQ(claims["mpc_payload_mismatch"]["measured"]["koopman_mpc_rmse_q1"].get<double>(), mpc_rmse);
  EXPECT_EQ(claims["mpc_payload_mismatch"]["holds"].get<bool>(), mpc_rmse <= fosmc_rmse);
  EXPECT_TRUE(claims["mpc_payload_mismatch"]["holds"].get<bool>()) << "must-show 2: MPC " << mpc_rmse << ", FOSMC " << fosmc_rmse;
  // claims.md: the section comes after the paper's claims and every table of the reproduction.
  const std::string md = ReadText(dir / "claims.md");
  const size_t heading = md.find("## Beyond the paper");
  ASSERT_NE(heading, std::string::npos);
  EXPECT_GT(heading, md.find("<!-- end:tuning -->"));
  for (const auto& [id, c] : claims) EXPECT_NE(md.find("| " + id + " |", heading), std::string::npos) << id;
}

TEST(ReproduceTest, PaperStudyIsComputedConsistentAndRepeatable) {
  const long kBudget = 8;  // the tuning study's budget per controller: enough to move, small to run
  const fs::path a = ScratchDir("reproduce_a"), b = ScratchDir("reproduce_b");
  for (const fs::path& dir : {a, b}) {
    const auto r = RunCli("reproduce --problem " + kPaper + " --out " + dir.string() + " --tuning-budget " +
                          std::to_string(kBudget) + " > /dev/null");
    ASSERT_EQ(r.status, 0) << r.err;
  }
  // Must-show 5: the same inputs give the same bytes.
  for (const char* file : {"report.json", "reproduction.json", "claims.md", "laws/report.json", "tuning/pid/tune.json",
                           "tuning/kfosmc/tune.json", "tuning/convergence.csv", "beyond/paper_task/report.json",
                           "beyond/payload_mismatch/koopman_mpc.csv"}) {
    EXPECT_EQ(ReadText(a / file), ReadText(b / file)) << file;
  }
  const Json rep = ReadJson(a / "reproduction.json");

  // Every claim has its computed parts; the ids are the (plus fosmc_sliding).
  std::set<std::string> ids;
  for (const auto& c : rep["claims"]) {
    ids.insert(c["id"].get<std::string>());
    EXPECT_TRUE(c["holds"].is_boolean());
    EXPECT_TRUE(c["measured"].is_object() && !c["measured"].empty()) << c["id"];
    EXPECT_FALSE(c["criterion"].get<std::string>().empty());
  }
  EXPECT_EQ(ids, (std::set<std::string>{"pid_error_4s", "kfosmc_zero_error", "fosmc_oscillation", "kfosmc_effort",
                                        "coriolis_energy", "fosmc_sampling", "fosmc_sliding"}));

  // Must-show 1: the corrected (default) law slides, max |s_j| over [1, 20] s <= 1e-3; the
  // shortcut settles near -0.35 (docs/paper_notes.md).
  const Json& sliding = ClaimById(rep, "fosmc_sliding");
  EXPECT_TRUE(sliding["holds"].get<bool>());
  EXPECT_LE(sliding["measured"]["max_abs_s_after_1s"]["problem_law"].get<double>(), 1e-3);
  EXPECT_GT(sliding["measured"]["max_abs_s_after_1s"]["shortcut"].get<double>(), 0.3);

  // Must-show 2 (paper gains): e1(4 s) = 0.85 is not "around 0.5". The energy claim fails: the
  // appendix term drifts by tens of joules (docs/paper_notes.md: 46.9 J).
  EXPECT_FALSE(ClaimById(rep, "pid_error_4s")["holds"].get<bool>());
  EXPECT_NEAR(ClaimById(rep, "pid_error_4s")["measured"]["e1_4s"].get<double>(), 0.849, 0.002);
  EXPECT_FALSE(ClaimById(rep, "coriolis_energy")["holds"].get<bool>());
  EXPECT_GT(rep["energy_drift"]["paper"].get<double>(), 10.0);
  EXPECT_LT(rep["energy_drift"]["lagrange"].get<double>(), 1e-6);

  // Must-show 3: the boundary, 2 µs wide, checked by simulate at both ends.
  const double stable = rep["fosmc_stability_boundary"]["stable_period"].get<double>();
  const double diverged = rep["fosmc_stability_boundary"]["diverged_period"].get<double>();
  EXPECT_GT(diverged, stable);
  EXPECT_LE(diverged - stable, 2e-6);
  EXPECT_EQ(Status(ScratchDir("reproduce_stable"), stable), "ok");
  EXPECT_EQ(Status(ScratchDir("reproduce_diverged"), diverged), "diverged");

  // Must-show 4: the identification study's numbers are koopctl validate's on the same files.
  for (const char* model : {"dmd", "edmdc"}) {
    for (const int h : {1, 10, 50}) {
      const fs::path out = ScratchDir("reproduce_validate") / "v.json";
      const auto r = RunCli("validate " + (a / "identification" / (std::string(model) + "_model.json")).string() + " " +
                            (a / "identification" / "test.csv").string() + " --horizon " + std::to_string(h) +
                            " --out " + out.string());
      ASSERT_EQ(r.status, 0) << r.err;
      const Json v = ReadJson(out);
      const Json& study = rep["identification"]["models"][model]["validation"][std::to_string(h)];
      ASSERT_EQ(study["nrmse"].size(), 4u);
      // The validate report may hold several horizons (issue 10): find ours, else the top level.
      const Json& measured = v.contains("nrmse") ? v : v["horizons"][std::to_string(h)];
      for (int i = 0; i < 4; ++i) {
        // Same model file, same data file, same code: equal to rounding (the study validates the
        // data in memory, validate reads it back from the CSV's shortest round-trip decimals).
        EXPECT_NEAR(study["nrmse"][i].get<double>(), measured["nrmse"][i].get<double>(),
                    1e-12 * std::abs(measured["nrmse"][i].get<double>()))
            << model << " h = " << h << " state " << i;
      }
    }
  }
  // EDMDc predicts the held-out data better than plain DMD at every horizon.
  for (const char* h : {"1", "10", "50"}) {
    const Json& dmd = rep["identification"]["models"]["dmd"]["validation"][h]["nrmse"];
    const Json& edmdc = rep["identification"]["models"]["edmdc"]["validation"][h]["nrmse"];
    EXPECT_LT(edmdc[2].get<double>(), dmd[2].get<double>()) << h;
  }

  // The figures exist, and the free arm is not in the paper's tracking figure.
  for (const char* png : {"koopman_eigenvalues.png", "prediction_dq1.png", "energy.png", "surface_s1.png",
                          "surface_s2.png", "mismatch_tracking_q1.png", "tracking_q1.png", "torque_tau1.png"}) {
    EXPECT_TRUE(fs::is_regular_file(a / "figures" / png)) << png;
    EXPECT_NE(ReadText(a / "figures" / "figures.md").find(png), std::string::npos) << png;
  }
  EXPECT_EQ(ReadText(a / "figures" / "tracking_q1.gp").find("free"), std::string::npos);
  const std::string surface = ReadText(a / "figures" / "surface_s1.gp");
  for (const char* law : {"fosmc_corrected_law", "fosmc_shortcut_law", "fosmc_paper_law"}) {
    EXPECT_NE(surface.find(law), std::string::npos) << law;
  }
  // The mismatch experiment's runs are in the reproduction.
  EXPECT_EQ(rep["mismatch"]["runs"].size(), 2u);

  // Issue 7 item 10: the tuning study, as `koopctl tune` writes it, and its convergence curve.
  ExpectTuningStudy(a, rep["tuning"], kBudget);
  EXPECT_TRUE(fs::is_regular_file(a / "figures" / "tuning_convergence.png"));
  ExpectBeyondStudy(a, rep);
}

TEST(ReproduceTest, PidGainsThatGiveHalfARadianMakeTheClaimHold) {
  // Must-show 2: with kp = [90, 90] e1(4 s) is about 0.50, and pid_error_4s holds.
  const fs::path problem = ProblemsCopy("reproduce_kp90", "/controllers/pid/kp", Json::array({90, 90}));
  const fs::path out = problem.parent_path().parent_path() / "out";
  const auto r = RunCli("reproduce --problem " + problem.string() + " --out " + out.string() +
                        " --tuning-budget 1 > /dev/null");
  ASSERT_EQ(r.status, 0) << r.err;
  const Json rep = ReadJson(out / "reproduction.json");
  const Json& claim = ClaimById(rep, "pid_error_4s");
  EXPECT_TRUE(claim["holds"].get<bool>()) << claim.dump();
  EXPECT_NEAR(claim["measured"]["e1_4s"].get<double>(), 0.5, 0.1);
}

TEST(ReproduceTest, AProblemWithoutThePapersControllersWritesNothing) {
  // Must-show 6: exit 2, one line naming the missing controller, and no output folder.
  const fs::path problem = ProblemsCopy("reproduce_bad", "/controllers", Json{{"pid", {{"type", "pid"}}}});
  const fs::path out = problem.parent_path().parent_path() / "out";
  const auto r = RunCli("reproduce --problem " + problem.string() + " --out " + out.string());
  testing::ExpectBadInput(r, "controllers.fosmc: missing", out);
  // A bad key deep inside a paper controller is caught before anything runs, too.
  const fs::path bad_key = ProblemsCopy("reproduce_bad_key", "/controllers/fosmc/alpha", -1);
  const auto r2 = RunCli("reproduce --problem " + bad_key.string() + " --out " + out.string());
  testing::ExpectBadInput(r2, "controllers.fosmc.alpha", out);
  // The tuning study needs the tuning blocks; that too is known before anything runs.
  const fs::path no_tuning = ProblemsCopy("reproduce_no_tuning", "/tuning", Json{{"pid", Json::object()}});
  const auto r3 = RunCli("reproduce --problem " + no_tuning.string() + " --out " + out.string());
  testing::ExpectBadInput(r3, "tuning.fosmc: missing", out);
}

// Issue 20, item 3: the committed results/paper is what the reproduction computes today, within
// `--compare`'s default tolerance (docs/reproducibility.md; on this machine type, the same bytes).
TEST(ReproduceTest, RegeneratedTreeMatchesTheCommittedOne) {
  // From the source folder with its relative paths, as scripts/reproduce.sh runs it: the outputs
  // record the problem's path as given.
  const fs::path out = ScratchDir("reproduce_compare") / "paper";
  const auto r = RunCli("reproduce --out " + out.string() + " --compare results/paper > " +
                            (out.parent_path() / "stdout.txt").string(),
                        KOOPCTL_SOURCE_DIR);
  const std::string printed = ReadText(out.parent_path() / "stdout.txt");
  EXPECT_EQ(r.status, 0) << r.err << printed.substr(std::min(printed.size(), printed.find("## Compared with")));
  EXPECT_NE(printed.find(" 0 differ"), std::string::npos);

  // --compare must name a folder that is not the output itself; refused before anything runs.
  const fs::path itself = ScratchDir("reproduce_compare_itself");
  const auto same = RunCli("reproduce --problem " + kPaper + " --out " + itself.string() + " --compare " +
                           itself.string());
  EXPECT_EQ(same.status, 2);
  EXPECT_NE(same.err.find("--compare is the --out folder"), std::string::npos) << same.err;
  const fs::path fresh = ScratchDir("reproduce_compare_bad") / "out";
  const auto missing = RunCli("reproduce --problem " + kPaper + " --out " + fresh.string() + " --compare " +
                              (fresh.parent_path() / "none").string());
  testing::ExpectBadInput(missing, "--compare: expected the folder of a committed reproduction", fresh);
}

}  // namespace
}  // namespace koopctl
