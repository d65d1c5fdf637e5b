// The identification workflow end to end (issue 10): plain CSVs with a sidecar, the identify
// summary, multi-horizon validate with predictions, timestamps as loggers write them, select.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <cstdio>
#include <fstream>
#include <random>

#include "cli_helpers.hpp"
#include "koopctl/core/config.hpp"
#include "koopctl/core/csv.hpp"

namespace koopctl {
namespace {

using testing::ExpectBadInput;
using testing::ReadText;
using testing::RunCli;
using testing::ScratchDir;
using testing::SourcePath;

const std::string kConfig = SourcePath("problems/arm_identify.json");

std::string Collect(const std::filesystem::path& out, const std::string& extra) {
  const auto r = RunCli("collect " + SourcePath("problems/arm_collect.json") + " " + extra + " --out " + out.string());
  EXPECT_EQ(r.status, 0) << r.err;
  return out.string();
}

// Writes `table` back as CSV, t through `format_t` (other columns at full precision).
void WriteCsv(const std::filesystem::path& path, const CsvTable& table,
              const std::function<std::string(long row, double t)>& format_t) {
  std::ofstream out(path);
  for (size_t c = 0; c < table.header.size(); ++c) out << (c ? "," : "") << table.header[c];
  out << "\n";
  for (long r = 0; r < table.rows(); ++r) {
    for (size_t c = 0; c < table.header.size(); ++c) {
      const double v = table.columns[c][r];
      out << (c ? "," : "") << (table.header[c] == "t" ? format_t(r, v) : FormatDouble(v));
    }
    out << "\n";
  }
}

double MeanNrmse(const Json& report, size_t horizon_index = 0) {
  double s = 0;
  const Json& nrmse = report["per_horizon"][horizon_index]["nrmse"];
  for (const auto& v : nrmse) s += v.get<double>();
  return s / static_cast<double>(nrmse.size());
}

TEST(IdentifyWorkflow, CollectWritesHeaderFirstAndASidecar) {
  const auto dir = ScratchDir("workflow_csv");
  Collect(dir / "d.csv", "--set collect.episodes=2 --set collect.samples=50 --set collect.seed=5");
  const std::string text = ReadText(dir / "d.csv");
  // The first line is the header: what pandas.read_csv and numpy.genfromtxt(names=True) take.
  EXPECT_EQ(text.substr(0, text.find('\n')), "t,q1,q2,dq1,dq2,tau1,tau2,episode");
  EXPECT_EQ(text.find('#'), std::string::npos);
  const Json sidecar = Json::parse(ReadText(dir / "d.csv.json"));
  EXPECT_EQ(sidecar["seed"], 5);
  EXPECT_EQ(sidecar["episodes"], 2);
  EXPECT_EQ(sidecar["sample_time"], 0.002);
  EXPECT_TRUE(sidecar.contains("koopctl_version"));
  EXPECT_NE(sidecar["command"].get<std::string>().find("--set collect.seed=5"), std::string::npos);
  // Readers still take # comments and `episode` in any column.
  const CsvTable table = ReadCsv(dir / "d.csv");
  std::ofstream moved(dir / "moved.csv");
  moved << "# a comment line from some other tool\nepisode,t,q1,q2,dq1,dq2,tau1,tau2\n";
  for (long r = 0; r < table.rows(); ++r) {
    moved << table.columns[7][r];
    for (int c = 0; c < 7; ++c) moved << "," << FormatDouble(table.columns[c][r]);
    moved << "\n";
  }
  moved.close();
  std::ofstream(dir / "dmd.json") << R"({"method": "dmd"})";
  for (const char* f : {"d.csv", "moved.csv"}) {
    const auto r = RunCli("identify " + (dir / f).string() + " --config " + (dir / "dmd.json").string() +
                          " --quiet --out " + (dir / (std::string(f) + ".model.json")).string());
    ASSERT_EQ(r.status, 0) << r.err;
  }
  EXPECT_EQ(Json::parse(ReadText(dir / "d.csv.model.json"))["A"],
            Json::parse(ReadText(dir / "moved.csv.model.json"))["A"]);
}

TEST(IdentifyWorkflow, IdentifyPrintsASummaryUnlessQuiet) {
  const auto dir = ScratchDir("workflow_summary");
  const std::string data = Collect(dir / "d.csv", "--set collect.episodes=6 --set collect.samples=300");
  const auto loud = RunCli("identify " + data + " --config " + kConfig + " --out " + (dir / "m.json").string());
  ASSERT_EQ(loud.status, 0) << loud.err;
  for (const char* field : {"koopctl identify: edmdc: 1794 snapshot pairs, 153 regressors, rank ", "(effective ",
                            "cond(Θ)", "per sample", "residual rms per state: q1 ", " dq2 ", "time: read ",
                            "solve ", "total "})
    EXPECT_NE(loud.err.find(field), std::string::npos) << field << " in\n" << loud.err;
  const Json fit = Json::parse(ReadText(dir / "m.json"))["fit"];
  for (const char* key : {"snapshots", "regressors", "rank", "effective_rank", "residual_rms_per_state", "timing",
                          "lambda", "factorization", "time"})
    EXPECT_TRUE(fit.contains(key)) << key;
  EXPECT_EQ(fit["snapshots"], 1794);
  EXPECT_EQ(fit["residual_rms_per_state"].size(), 4u);
  const auto quiet = RunCli("identify " + data + " --config " + kConfig + " --quiet --out " + (dir / "q.json").string());
  ASSERT_EQ(quiet.status, 0);
  EXPECT_EQ(quiet.err, "");
}

TEST(IdentifyWorkflow, MultiHorizonValidateEqualsSingleRunsAndWritesPredictions) {
  const auto dir = ScratchDir("workflow_validate");
  const std::string train = Collect(dir / "train.csv", "--set collect.episodes=8 --set collect.samples=300");
  const std::string test = Collect(dir / "test.csv", "--set collect.episodes=3 --set collect.samples=200 --set collect.seed=2");
  const std::string model = (dir / "m.json").string();
  ASSERT_EQ(RunCli("identify " + train + " --config " + kConfig + " --quiet --out " + model).status, 0);
  const auto all = RunCli("validate " + model + " " + test + " --horizon 1,10,50 --predictions " +
                          (dir / "pred.csv").string() + " --out " + (dir / "all.json").string());
  ASSERT_EQ(all.status, 0) << all.err;
  const Json report = Json::parse(ReadText(dir / "all.json"));
  ASSERT_EQ(report["per_horizon"].size(), 3u);
  const int horizons[] = {1, 10, 50};
  for (int i = 0; i < 3; ++i) {
    const auto one = RunCli("validate " + model + " " + test + " --horizon " + std::to_string(horizons[i]) +
                            " --out " + (dir / "one.json").string());
    ASSERT_EQ(one.status, 0) << one.err;
    const Json single = Json::parse(ReadText(dir / "one.json"));
    // Identical: the same operations in the same order, not merely close.
    EXPECT_EQ(report["per_horizon"][i]["rmse"], single["rmse"]) << horizons[i];
    EXPECT_EQ(report["per_horizon"][i]["nrmse"], single["nrmse"]) << horizons[i];
    EXPECT_EQ(report["per_horizon"][i]["windows"], single["windows"]) << horizons[i];
  }
  // Errors grow with the horizon on this arm (a chaotic-ish double pendulum under excitation).
  EXPECT_LT(MeanNrmse(report, 0), MeanNrmse(report, 1));
  EXPECT_LT(MeanNrmse(report, 1), MeanNrmse(report, 2));
  // The predictions file: one row per window and horizon; its rms error is the report's rmse.
  const CsvTable pred = ReadCsv(dir / "pred.csv");
  long rows = 0;
  for (int i = 0; i < 3; ++i) rows += report["per_horizon"][i]["windows"].get<long>();
  EXPECT_EQ(pred.rows(), rows);
  double sse = 0;
  long n = 0;
  for (long r = 0; r < pred.rows(); ++r) {
    if (pred.columns[pred.Column("horizon")][r] != 10) continue;
    const double e = pred.columns[pred.Column("dq1_pred")][r] - pred.columns[pred.Column("dq1_true")][r];
    sse += e * e, ++n;
  }
  // 1e-9: the CSV holds shortest round-trip decimals of the same doubles.
  EXPECT_NEAR(std::sqrt(sse / n), report["per_horizon"][1]["rmse"][2].get<double>(),
              1e-9 * report["per_horizon"][1]["rmse"][2].get<double>());
  // A range: 1:5 is five horizons.
  ASSERT_EQ(RunCli("validate " + model + " " + test + " --horizon 1:5 --out " + (dir / "r.json").string()).status, 0);
  EXPECT_EQ(Json::parse(ReadText(dir / "r.json"))["horizons"], Json({1, 2, 3, 4, 5}));
  // plot draws the validate report: nrmse against horizon, predicted against true.
  const auto plot = RunCli("plot " + (dir / "all.json").string() + " --out " + (dir / "figs").string());
  ASSERT_EQ(plot.status, 0) << plot.err;
  for (const char* png : {"nrmse_horizon.png", "prediction_episode.png"})
    EXPECT_EQ(ReadText(dir / "figs" / png).substr(0, 4), "\x89PNG") << png;
  ExpectBadInput(RunCli("validate " + model + " " + test + " --horizon 0,3 --out " + (dir / "bad.json").string()),
                 "--horizon", dir / "bad.json");
}

// A 128 Hz log printed with 5 significant digits: rounding, not jitter.
TEST(IdentifyWorkflow, TimestampsWithFiveSignificantDigitsIdentifyWithNoOptions) {
  const auto dir = ScratchDir("workflow_digits");
  Collect(dir / "d.csv", "--set collect.episodes=4 --set collect.samples=128 --set collect.sample_time=0.0078125");
  WriteCsv(dir / "five.csv", ReadCsv(dir / "d.csv"), [](long, double t) {
    char b[32];
    std::snprintf(b, sizeof b, "%.5g", t);
    return std::string(b);
  });
  std::ofstream(dir / "dmd.json") << R"({"method": "dmd"})";
  const auto r = RunCli("identify " + (dir / "five.csv").string() + " --config " + (dir / "dmd.json").string() +
                        " --quiet --out " + (dir / "m.json").string());
  ASSERT_EQ(r.status, 0) << r.err;
  const Json time = Json::parse(ReadText(dir / "m.json"))["fit"]["time"];
  EXPECT_GT(time["max_relative_deviation"].get<double>(), 1e-5);  // the rounding is there
  EXPECT_LT(std::abs(time["mean_step"].get<double>() - 0.0078125), 1e-7);
  EXPECT_EQ(time["resample"], "none");
}

// Rows of a fine log (10 fine steps per coarse step) at coarse times k dt + δ_k: states linear
// between the fine samples around that time (0.2 ms apart: the interpolation error is far below
// the model's), torques the fine zero-order hold in force then. δ = 0 gives the uniform log.
CsvTable Resampled(const CsvTable& fine, const std::function<double(long k, bool edge)>& delta) {
  CsvTable out;
  out.source = fine.source;
  out.header = fine.header;
  out.columns.resize(fine.header.size());
  const auto& episode = fine.columns[fine.Column("episode")];
  for (long begin = 0; begin < fine.rows();) {
    long end = begin;
    while (end < fine.rows() && episode[end] == episode[begin]) ++end;
    const long coarse = (end - begin - 1) / 10 + 1;
    for (long k = 0; k < coarse; ++k) {
      const double d = delta(k, k == 0 || k + 1 == coarse);
      const double f = 10.0 * (static_cast<double>(k) + d);
      const long i0 = begin + static_cast<long>(std::floor(f));
      const double w = f - std::floor(f);
      for (size_t c = 0; c < fine.header.size(); ++c) {
        const std::string& name = fine.header[c];
        const auto& col = fine.columns[c];
        const bool held = name == "tau1" || name == "tau2" || name == "episode";
        out.columns[c].push_back(held || w == 0 ? col[i0] : (1 - w) * col[i0] + w * col[i0 + 1]);
      }
      out.columns[0].back() = 0.002 * (static_cast<double>(k) + d);
      out.lines.push_back(static_cast<long>(out.lines.size()) + 2);
    }
    begin = end;
  }
  return out;
}

// ±2% jitter in t: refused without resample (naming the row and the step), identified with it,
// and the model predicts held-out data within 10% of the nrmse of the model of the uniform log.
TEST(IdentifyWorkflow, JitteredLogIsRefusedWithoutResampleAndIdentifiedWithIt) {
  const auto dir = ScratchDir("workflow_jitter");
  // The same runs logged at 0.2 ms, from which the 2 ms logs are taken.
  const std::string fine = " --set collect.sample_time=0.0002 --set collect.samples=";
  const CsvTable train = ReadCsv(Collect(dir / "fine.csv", "--set collect.episodes=12" + fine + "4001"));
  const CsvTable test = ReadCsv(Collect(dir / "fine_test.csv", "--set collect.episodes=4 --set collect.seed=2" + fine + "3001"));
  const auto format = [](long, double t) { return FormatDouble(t); };
  WriteCsv(dir / "u.csv", Resampled(train, [](long, bool) { return 0.0; }), format);
  WriteCsv(dir / "test.csv", Resampled(test, [](long, bool) { return 0.0; }), format);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02);
  std::vector<double> deltas(train.rows());
  for (double& d : deltas) d = jitter(rng);
  long next = 0;
  // δ_k: seeded draws, 0 at the episode's first and last sample (they stay inside the fine log).
  WriteCsv(dir / "jit.csv", Resampled(train, [&](long, bool edge) { return edge ? 0.0 : deltas[next++ % deltas.size()]; }),
           format);
  const std::string uniform = (dir / "u.csv").string(), jittered = (dir / "jit.csv").string();
  ExpectBadInput(RunCli("identify " + jittered + " --config " + kConfig + " --out " + (dir / "refused.json").string()),
                 "is off the uniform grid t0 + k dt", dir / "refused.json");
  const auto refused = RunCli("identify " + jittered + " --config " + kConfig + " --out " + (dir / "refused.json").string());
  EXPECT_NE(refused.err.find("jit.csv: line "), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("resample"), std::string::npos) << refused.err;
  Json resample = Json::parse(ReadText(kConfig));
  resample["time"] = {{"resample", "linear"}};
  std::ofstream(dir / "resample.json") << resample.dump();
  const auto fit = RunCli("identify " + jittered + " --config " + (dir / "resample.json").string() + " --quiet --out " +
                          (dir / "jit_model.json").string());
  ASSERT_EQ(fit.status, 0) << fit.err;
  EXPECT_EQ(Json::parse(ReadText(dir / "jit_model.json"))["fit"]["time"]["resample"], "linear");
  ASSERT_EQ(RunCli("identify " + uniform + " --config " + kConfig + " --quiet --out " + (dir / "u_model.json").string()).status, 0);
  double nrmse[2];
  int m = 0;
  for (const char* model : {"u_model.json", "jit_model.json"}) {
    const auto v = RunCli("validate " + (dir / model).string() + " " + (dir / "test.csv").string() +
                          " --horizon 10 --out " + (dir / "v.json").string());
    ASSERT_EQ(v.status, 0) << v.err;
    nrmse[m++] = MeanNrmse(Json::parse(ReadText(dir / "v.json")));
  }
  std::cout << "held-out nrmse at horizon 10: uniform log " << nrmse[0] << ", jittered log resampled " << nrmse[1] << "\n";
  EXPECT_LE(nrmse[1], 1.1 * nrmse[0]);  // the issue's bar
}

TEST(IdentifyWorkflow, SelectPicksItsTableMinimumTheSameForOneAndTwoThreads) {
  const auto dir = ScratchDir("workflow_select");
  // Enough data per training fold (6 episodes) for the 153 regressors not to overfit.
  const std::string data = Collect(dir / "d.csv", "--set collect.episodes=9 --set collect.samples=500");
  const std::string grid = " --grid \"regularization.lambda=[1e-10,1e-8,1e-6]\" --grid \"dictionary[2].degree=[2,3]\"";
  for (const char* threads : {"1", "2"}) {
    const auto r = RunCli("select " + data + " --config " + kConfig + grid + " --folds 3 --horizon 10 --quiet --threads " +
                          threads + " --out " + (dir / threads).string());
    ASSERT_EQ(r.status, 0) << r.err;
  }
  EXPECT_EQ(ReadText(dir / "1" / "select.json"), ReadText(dir / "2" / "select.json"));
  EXPECT_EQ(ReadText(dir / "1" / "model.json"), ReadText(dir / "2" / "model.json"));
  const Json s = Json::parse(ReadText(dir / "1" / "select.json"));
  ASSERT_EQ(s["table"].size(), 6u);
  double lowest = INFINITY;
  for (const auto& row : s["table"]) {
    ASSERT_EQ(row["fold_nrmse"].size(), 3u);
    // A candidate that diverged in a fold has no mean (null) and cannot be the best.
    if (row["mean_nrmse"].is_null()) EXPECT_GT(row["diverged_folds"].get<int>(), 0);
    else lowest = std::min(lowest, row["mean_nrmse"].get<double>());
  }
  EXPECT_EQ(s["best"]["mean_nrmse"].get<double>(), lowest);
  const Json best = Json::parse(ReadText(dir / "1" / "best_config.json"));
  EXPECT_EQ(best["regularization"]["lambda"], s["best"]["values"]["regularization.lambda"]);
  EXPECT_EQ(best["dictionary"][2]["degree"], s["best"]["values"]["dictionary[2].degree"]);
  // The refitted model is the best config on all the data.
  EXPECT_EQ(Json::parse(ReadText(dir / "1" / "model.json"))["fit"]["snapshots"], 9 * 499);
  ExpectBadInput(RunCli("select " + data + " --config " + kConfig + " --grid \"nothere.x=[1]\" --out " +
                        (dir / "bad").string()),
                 "/nothere", dir / "bad");
  ExpectBadInput(RunCli("select " + data + " --config " + kConfig + grid + " --folds 10 --out " + (dir / "bad").string()),
                 "9 episodes for --folds 10", dir / "bad");
}

}  // namespace
}  // namespace koopctl
