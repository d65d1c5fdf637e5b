// The reproduction's summary: reproduction.json and claims.md, from the numbers in memory.

#include <cstdio>
#include <sstream>

#include "koopctl/app/reproduce_steps.hpp"
#include "koopctl/version.hpp"

namespace koopctl::app {
namespace {

std::string G(double v, const char* format = "%.3g") {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}
std::string F(double v, int digits = 3) { return G(v, ("%." + std::to_string(digits) + "f").c_str()); }

std::string Pair(const Json& v, int digits = 3) {
  return F(v[0].get<double>(), digits) + ", " + F(v[1].get<double>(), digits);
}

// A measured-values object in one line: "key = value; key.sub = value".
std::string Flatten(const Json& j, const std::string& prefix = "") {
  std::string out;
  for (const auto& [key, value] : j.items()) {
    const std::string name = prefix.empty() ? key : prefix + "." + key;
    std::string part = value.is_object() ? Flatten(value, name)
                       : value.is_number() ? name + " = " + G(value.get<double>())
                                           : name + " = " + value.dump();
    out += (out.empty() ? "" : "; ") + part;
  }
  return out;
}

// A table cell: a "|" in the text (|e1(4 s)|) would end the cell in Markdown.
std::string Cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string Status(const Json& run) {
  return run["status"] == "ok" ? "ok" : "diverged at " + F(run["t_end"].get<double>(), 4) + " s";
}

double Sum(const Json& m, const char* key) { return m[key][0].get<double>() + m[key][1].get<double>(); }

std::string Surface(const Json& run) {
  const Json& m = run["metrics"];
  return m.contains("max_abs_surface") && run["status"] == "ok" ? G(std::max(m["max_abs_surface"][0].get<double>(),
                                                                             m["max_abs_surface"][1].get<double>()))
                                                                : "-";
}

// One row per run: the quantities the paper's figures show.
void RunsTable(std::ostringstream& t, const std::vector<std::pair<std::string, const Json*>>& rows) {
  t << "| run | acts on | status | e(4 s) joint 1, 2 [rad] | IAE 1 + 2 | RMSE joint 1, 2 [rad] | peak \\|τ\\| 1, 2 | "
       "∫τ² dt 1, 2 | Σ\\|Δτ\\| 1, 2 | ė reversals/s 1, 2 | max \\|s\\| after 1 s |\n"
    << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& [label, run] : rows) {
    const Json& m = (*run)["metrics"];
    t << "| " << label << " | " << run->value("acts_on", "arm") << " | " << Status(*run) << " | "
      << (m["error_at"].contains("4") ? Pair(m["error_at"]["4"]) : "-") << " | " << F(Sum(m, "iae"), 2) << " | "
      << Pair(m["rmse"]) << " | " << G(m["max_abs_torque"][0].get<double>()) << ", "
      << G(m["max_abs_torque"][1].get<double>()) << " | " << G(m["effort"][0].get<double>()) << ", "
      << G(m["effort"][1].get<double>()) << " | " << Pair(m["torque_variation"], 0) << " | "
      << Pair(m["oscillation"], 2) << " | " << Surface(*run) << " |\n";
  }
}

std::vector<std::pair<std::string, const Json*>> Rows(const Json& runs, const std::string& prefix = "") {
  std::vector<std::pair<std::string, const Json*>> rows;
  for (const auto& run : runs) rows.emplace_back(prefix + run["name"].get<std::string>(), &run);
  return rows;
}

void ClaimsTable(std::ostringstream& md, const std::vector<Claim>& claims) {
  md << "| id | the paper | criterion | measured | holds | verdict |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const auto& c : claims) {
    md << "| " << c.id << " | " << Cell(c.claim) << " | " << Cell(c.criterion) << " | " << Cell(Flatten(c.measured))
       << " | " << (c.holds ? "yes" : "no") << " | " << Cell(c.verdict) << " |\n";
  }
}

void IdentificationTable(std::ostringstream& md, const Json& study) {
  md << "| model | lifted states | spectral radius |";
  for (int h : kStudyHorizons) md << " nrmse q1, q2, dq1, dq2 at " << h << " step" << (h > 1 ? "s" : "") << " |";
  md << "\n| --- | --- | --- |";
  for (size_t i = 0; i < kStudyHorizons.size(); ++i) md << " --- |";
  md << "\n";
  for (const char* name : {"dmd", "edmdc"}) {
    const Json& m = study["models"][name];
    md << "| " << name << " | " << m["lifted_dim"].get<int>() << " | " << G(m["spectral_radius"].get<double>(), "%.6f")
       << " |";
    for (int h : kStudyHorizons) {
      std::string cells;
      for (const auto& v : m["validation"][std::to_string(h)]["nrmse"]) cells += (cells.empty() ? "" : ", ") + G(v.get<double>(), "%.2g");
      md << " " << cells << " |";
    }
    md << "\n";
  }
}

// Gains as "label value" pairs.
std::string Gains(const Json& labels, const Json& values) {
  std::string out;
  for (size_t i = 0; i < labels.size(); ++i) {
    out += (i ? ", " : "") + labels[i].get<std::string>() + " " + G(values[i].get<double>());
  }
  return out;
}

void TuningTable(std::ostringstream& md, const Json& study) {
  md << "| controller | evaluations | paper gains | cost | tuned gains | cost | tuned / paper | tuned run: saturation "
        "time 1, 2 [s] | tuned run: peak applied / commanded \\|τ\\| 1, 2 [N·m] | feasible: paper, tuned |\n"
     << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& [name, c] : study["controllers"].items()) {
    const Json &paper = c["paper"], &tuned = c["tuned"];
    md << "| " << name << " | " << c["evaluations"].get<long>() << " | " << Gains(c["parameters"], paper["values"])
       << " | " << G(paper["cost"].get<double>(), "%.4g") << " | " << Gains(c["parameters"], tuned["values"]) << " | "
       << G(tuned["cost"].get<double>(), "%.4g") << " | " << F(c["tuned_over_paper"].get<double>(), 2) << "× | "
       << G(tuned["saturation_time"][0].get<double>(), "%.2g") << ", "
       << G(tuned["saturation_time"][1].get<double>(), "%.2g") << " | " << G(tuned["max_abs_torque"][0].get<double>())
       << ", " << G(tuned["max_abs_torque"][1].get<double>()) << " / "
       << G(tuned["max_abs_commanded_torque"][0].get<double>()) << ", "
       << G(tuned["max_abs_commanded_torque"][1].get<double>()) << " | "
       << (paper["feasible"].get<bool>() ? "yes" : "no") << ", " << (tuned["feasible"].get<bool>() ? "yes" : "no")
       << " |\n";
  }
}

}  // namespace

Json ReproductionJson(const Reproduction& r) {
  Json out;
  out["koopctl_version"] = kVersion;
  out["command"] = "reproduce";
  out["problem"] = r.problem.string();
  out["claims"] = Json::array();
  for (const auto& c : r.claims) out["claims"].push_back(c.ToJson());
  out["laws"] = r.laws["runs"];
  out["variants"] = r.variants;
  out["fosmc_stability_boundary"] = r.boundary.ToJson();
  out["energy_drift"] = {{"lagrange", r.energy.drift_lagrange}, {"paper", r.energy.drift_paper}, {"csv", "energy.csv"}};
  out["identification"] = r.identification;
  out["mismatch"] = {{"problem", r.mismatch["problem"].value("name", "")}, {"report", "mismatch/report.json"},
                     {"runs", r.mismatch["runs"]}};
  out["tuning"] = r.tuning;
  out["figures"] = r.figures;
  if (!r.beyond.is_null()) out["beyond_the_paper"] = r.beyond;
  return out;
}

std::string ClaimsMarkdown(const Reproduction& r) {
  std::ostringstream md;
  md << "# Reproduction of Rahmani & Redkar (2023), section 8\n\n"
     << "Generated by `koopctl reproduce` (koopctl " << kVersion << ") from `" << r.problem.string()
     << "`; every number below is in `reproduction.json` and `report.json` beside this file. Every verdict is "
        "computed: `holds` follows from the criterion and the measured values (src/app/claims.cpp). All FOSMC and "
        "KFOSMC runs use the fast GL operators of the problem file (tolerance 1e-10; "
        "tests/control/fosmc_fast_test.cpp bounds their gap from the exact full-memory sums).\n\n"
     << "## Claims\n\n<!-- begin:claims -->\n";
  ClaimsTable(md, r.claims);
  md << "<!-- end:claims -->\n\n## The paper's runs (20 s unless diverged)\n\n<!-- begin:runs -->\n";
  RunsTable(md, Rows(r.report["runs"]));
  md << "<!-- end:runs -->\n\nRuns that act on the model (`kfosmc_model_space`) report the model's state and input, not "
        "the arm's. ė reversals/s: the oscillation index (report/metrics.hpp).\n\n"
     << "## Three sliding laws (fractional_surface.hpp)\n\n"
     << "`corrected` cancels the exact derivative of s, initial-value terms included (the default); `shortcut` "
        "takes D^(1±μ) e = D^(±μ) ė and drops them; `paper` is eqs. (9)-(12) as printed. The corrected law's peak "
        "torque is its one-sample kick α T^-μ ė(0) at t = 0, real for any law that makes s slide from ė(0) ≠ 0; "
        "`fosmc_torque_limit_50` below clips it with `plant.torque_limit`. Figures: `figures/surface_s1.png`, "
        "`figures/surface_s2.png`.\n\n<!-- begin:laws -->\n";
  RunsTable(md, Rows(r.laws["runs"]));
  md << "<!-- end:laws -->\n\n## Variants where the paper is silent\n\n";
  std::vector<std::pair<std::string, const Json*>> variants;
  for (const auto& [name, run] : r.variants.items()) variants.emplace_back(name, &run);
  RunsTable(md, variants);
  for (const auto& [name, run] : r.variants.items()) {
    if (run.contains("note")) md << "\n`" << name << "`: " << run["note"].get<std::string>() << ".";
  }
  md << "\n\n## FOSMC stability boundary\n\n<!-- begin:boundary -->\nBisected over the control period with the "
        "problem's gains (" << r.boundary.runs << " runs of the full horizon): stable at "
     << G(r.boundary.stable_period * 1e3, "%.4g") << " ms, diverges at " << G(r.boundary.diverged_period * 1e3, "%.4g")
     << " ms.\n<!-- end:boundary -->\n\n## Identification study\n\n"
     << "Training and held-out data collected on the paper's arm (`" << r.identification["collect"].dump()
     << "`), plain DMD (identity lift, inputs through B) and the recommended EDMDc (`"
     << r.identification["config"]["edmdc"].get<std::string>()
     << "`), validated on the held-out data (koopman::Validate, as `koopctl validate`). Files in `identification/`; "
        "figures `figures/koopman_eigenvalues.png`, `figures/prediction_dq1.png`.\n\n<!-- begin:identification -->\n";
  IdentificationTable(md, r.identification);
  md << "<!-- end:identification -->\n\n## Model mismatch (`" << r.mismatch["problem"].value("name", "")
     << "`)\n\n" << r.mismatch["problem"].value("description", "") << "\n\n<!-- begin:mismatch -->\n";
  RunsTable(md, Rows(r.mismatch["runs"]));
  md << "<!-- end:mismatch -->\n\n## Tuned gains (`koopctl tune`, tuning/)\n\n"
     << "Each controller tuned by the problem's tuning block: cost `" << r.tuning["cost"].dump() << "`"
     << " over the 20 s run, under an actuator limit of 50 N·m set for tuning only, with the constraint "
        "saturation_time <= 0.02 s per joint (an NLopt inequality over the run), COBYLA from the paper's gains, "
     << r.tuning["budget"].get<long>() << " evaluations, seed " << r.tuning["seed"].get<std::uint64_t>()
     << ". Both points are simulated under the limit; `tuning/<controller>/tuned_problem.json` repeats the tuned "
        "run with `koopctl simulate`. Figure: `figures/tuning_convergence.png`.\n\n<!-- begin:tuning -->\n";
  TuningTable(md, r.tuning);
  md << "<!-- end:tuning -->\n\nFigures: `figures/`, listed with captions in `figures/figures.md`.\n";
  if (!r.beyond.is_null()) md << BeyondMarkdown(r.beyond);
  return md.str();
}

}  // namespace koopctl::app
