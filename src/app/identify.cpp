#include "koopctl/app/identify.hpp"

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "koopctl/core/csv.hpp"
#include "koopctl/core/dist.hpp"
#include "koopctl/core/resources.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/io/output.hpp"
#include "koopctl/io/trajectory.hpp"
#include "koopctl/koopman/validate.hpp"
#include "koopctl/version.hpp"

namespace koopctl::app {

std::vector<std::string> StateColumns(const koopman::IdentifyConfig& config) {
  return config.state.value_or(std::vector<std::string>{"q1", "q2", "dq1", "dq2"});
}

std::vector<std::string> InputColumns(const koopman::IdentifyConfig& config) {
  if (config.input) return *config.input;
  if (config.method == koopman::Method::kEdmd) return {};
  return {"tau1", "tau2"};
}

Json ModelReport(const koopman::IdentifyResult& result) {
  Json model = result.model.ToJson();
  Json& fit = model["fit"];
  fit["status"] = result.status == koopman::IdentifyStatus::kConverged ? "converged" : "no_convergence";
  fit["message"] = result.message;
  fit["snapshots"] = result.snapshots;
  fit["regressors"] = result.regressors;
  fit["residual_rms"] = result.residual_rms;
  fit["rank"] = result.rank;
  fit["effective_rank"] = result.effective_rank;
  return model;
}

std::string LiftedCsv(const koopman::KoopmanModel& model, const koopman::Trajectories& data) {
  const int p = model.lifted_dim(), q = model.feature_dim(), d = model.delay();
  std::string csv = "episode";
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string.
  for (int i = 0; i < p; ++i) csv.append(",z").append(std::to_string(i));
  for (int i = 0; i < q; ++i) csv.append(",phi").append(std::to_string(i));
  csv += '\n';
  for (size_t e = 0; e < data.states.size(); ++e) {
    const MatrixX& X = data.states[e];
    for (long k = d; k < X.rows(); ++k) {
      const VectorX x_aug = model.AugmentState(X.topRows(k + 1));
      const VectorX u = data.inputs.empty() ? VectorX() : VectorX(data.inputs[e].row(k).transpose());
      const VectorX z = model.Lift(x_aug), phi = model.InputFeatures(x_aug, u);
      csv += std::to_string(e);
      for (double v : z) csv.append(",").append(FormatDouble(v));
      for (double v : phi) csv.append(",").append(FormatDouble(v));
      csv += '\n';
    }
  }
  return csv;
}

void RequireModelStep(const koopman::Trajectories& data, const koopman::KoopmanModel& model,
                      const std::string& model_source) {
  const double tolerance = model.time().tolerance;
  KOOPCTL_THROW_UNLESS(std::abs(data.dt - model.dt()) <= tolerance * model.dt(),
                       data.source << ": t: mean step " << FormatDouble(data.dt) << " s differs from the model's dt "
                                   << FormatDouble(model.dt()) << " s (" << model_source
                                   << ") by more than time.tolerance " << tolerance);
}

Json Identify(const IdentifyArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const int threads = args.threads.value_or(static_cast<int>(tbb::info::default_concurrency()));
  const tbb::global_control pool(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(std::max(1, threads)));
  // Under mpirun every rank reads the data (checked: a file one rank cannot read is every rank's
  // failure) and Identify splits the sums over the pairs; without it, one process as always.
  const bool distributed = dist::Size() > 1;
  std::optional<koopman::IdentifyConfig> config;
  std::optional<koopman::Trajectories> data;
  dist::Checked([&] {
    std::vector<std::filesystem::path> inputs = args.data;
    inputs.push_back(args.config);
    std::vector<io::OutputPath> outputs{args.out};
    if (!args.lifted.empty()) {
      outputs.emplace_back(args.lifted, "--lifted " + args.lifted.string());
      outputs.push_back(io::SidecarOutput(args.lifted, "--lifted"));
    }
    io::GuardOutputs(inputs, outputs);
    const Json config_json = ReadJsonFile(args.config);
    config.emplace(koopman::IdentifyConfig::FromJson(config_json, args.config.string()));
    data.emplace(io::ReadTrajectories(args.data, StateColumns(*config), InputColumns(*config), config->time));
  });
  const double read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  koopman::IdentifyResult result = koopman::Identify(*data, *config, distributed);
  // Reading the CSVs is a phase of the command, ahead of Identify's own.
  Json timing = {{"read_s", read_s}};
  timing.update(result.timing);
  result.timing = timing;
  result.seconds += read_s;
  Json model = ModelReport(result);
  // Wall times, as the summary prints them: the one part of the file that differs between runs
  // (models written inside simulate and reproduce leave them out to stay byte-reproducible).
  model["fit"]["timing"] = result.timing;
  model["fit"]["seconds"] = result.seconds;
  // Provenance lives under "fit": the model loader accepts only the model's own keys elsewhere.
  Json files = Json::array();
  for (const auto& d : args.data) files.push_back(d.string());
  model["fit"]["data"] = files;
  model["fit"]["config"] = config->ToJson();
  model["fit"]["koopctl_version"] = kVersion;
  // Rank 0 writes, checked: its failure to write is every rank's exit status too.
  dist::Checked([&] {
    if (!dist::IsRoot()) return;
    io::OutputSet out;
    if (!args.lifted.empty()) {
      out.Add(args.lifted, LiftedCsv(result.model, *data));
      out.AddJson(io::SidecarOutput(args.lifted, "--lifted").path,
                  {{"koopctl_version", kVersion}, {"model", args.out.string()}, {"data", model["fit"]["data"]},
                   {"z_names", result.model.lifted_names()}, {"phi_names", model["feature_names"]},
                   {"note", "row k: episode, z = ψ(x̃_k) (z0..), φ_k = [u_k, ψ_u(x_k) ⊗ u_k] (phi0..) for every usable "
                            "sample k >= delay; snapshot pairs are consecutive rows of one episode"}});
    }
    out.AddJson(args.out, model);  // last: the set's mark (io::OutputSet)
    out.Commit();
    if (args.log) {
      *args.log << "koopctl identify: " << result.Summary();
      if (distributed) *args.log << "  ranks: " << dist::Size() << " (the sums over the pairs split among them)\n";
    }
  });
  return model;
}

Json Validate(const ValidateArgs& args) {
  // Under mpirun every rank reads the model and the data (checked, as identify's), predicts a
  // block of the episodes and gets the whole result; with --predictions, one rank's CSV holds
  // every row, so each rank predicts everything. Rank 0 writes.
  const bool distributed = dist::Size() > 1 && args.predictions.empty();
  std::optional<koopman::KoopmanModel> model_read;
  std::optional<koopman::Trajectories> data_read;
  dist::Checked([&] {
    std::vector<std::filesystem::path> inputs = args.data;
    inputs.push_back(args.model);
    std::vector<io::OutputPath> outputs{args.out};
    if (!args.predictions.empty()) outputs.emplace_back(args.predictions, "--predictions " + args.predictions.string());
    io::GuardOutputs(inputs, outputs);
    model_read.emplace(koopman::KoopmanModel::FromJson(ReadJsonFile(args.model), args.model.string()));
    data_read.emplace(io::ReadTrajectories(args.data, model_read->state_names(), model_read->input_names(),
                                           model_read->time()));
    RequireModelStep(*data_read, *model_read, args.model.string());
  });
  const koopman::KoopmanModel& model = *model_read;
  const koopman::Trajectories& data = *data_read;
  std::string predictions;
  koopman::PredictionSink sink;
  if (!args.predictions.empty()) {
    // Held in memory until written: a row per window and horizon, at most about 24 bytes per
    // number; refused before any row is made.
    double samples = 0;
    for (const auto& X : data.states) samples += static_cast<double>(X.rows());
    const double numbers = 4.0 + 2.0 * static_cast<double>(model.state_names().size());
    dist::Checked([&] {
      CheckMemory(samples * static_cast<double>(args.horizons.size()) * numbers * 24,
                  "--predictions " + args.predictions.string(),
                  std::to_string(args.horizons.size()) + " horizons x " + FormatDouble(samples) + " windows");
    });
    predictions = "episode,start,horizon,t";
    for (const auto& name : model.state_names()) predictions.append(",").append(name).append("_pred");
    for (const auto& name : model.state_names()) predictions.append(",").append(name).append("_true");
    predictions += '\n';
    sink = [&](size_t episode, long start, int horizon, const VectorX& predicted, const VectorX& truth) {
      predictions += std::to_string(episode) + ',' + std::to_string(start) + ',' + std::to_string(horizon) + ',' +
                     FormatDouble(static_cast<double>(start + horizon) * data.dt);
      for (double v : predicted) predictions += ',' + FormatDouble(v);
      for (double v : truth) predictions += ',' + FormatDouble(v);
      predictions += '\n';
    };
  }
  std::optional<koopman::ValidationResult> validated;
  // The checks inside see the same data on every rank, so they fail on every rank alike.
  dist::Checked([&] { validated.emplace(koopman::Validate(model, data, args.horizons, sink, distributed)); });
  const koopman::ValidationResult& result = *validated;
  Json report = result.ToJson();
  report["koopctl_version"] = kVersion;
  report["command"] = "validate";
  report["model"] = args.model.string();
  Json files = Json::array();
  for (const auto& d : args.data) files.push_back(d.string());
  report["data"] = files;
  if (!args.predictions.empty()) {
    // Relative to the report's folder when beside it, so `koopctl plot` finds it after a move.
    const auto rel = std::filesystem::relative(args.predictions, args.out.parent_path().empty() ? "." : args.out.parent_path());
    report["predictions"] = rel.empty() ? args.predictions.string() : rel.string();
  }
  dist::Checked([&] {
    if (!dist::IsRoot()) return;
    io::OutputSet out;
    if (!args.predictions.empty()) out.Add(args.predictions, std::move(predictions));
    out.AddJson(args.out, report);
    out.Commit();
  });
  return report;
}

}  // namespace koopctl::app
