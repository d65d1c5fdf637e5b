#include "koopctl/koopman/identify.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>

#include "data_select.hpp"
#include "fit.hpp"
#include "lifted_pairs.hpp"
#include "koopctl/core/dist.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/core/resources.hpp"
#include "koopctl/koopman/dictionaries/concatenation.hpp"

namespace koopctl::koopman {
namespace {

using internal::Snapshots;

// Lifts every usable sample (index >= delay) of every episode: column k of features[e] is
// [ψ(x̃_{d+k}); u_{d+k}; ψ_u(x_{d+k}) ⊗ u_{d+k}].
Snapshots Lift(const ConcatenatedDictionary& lift, const ConcatenatedDictionary& input_lift,
               const std::vector<MatrixX>& states, const std::vector<MatrixX>& inputs) {
  Snapshots s;
  const int d = lift.delay(), n = lift.state_dim();
  const int m = inputs.empty() ? 0 : static_cast<int>(inputs[0].cols());
  s.p = lift.size();
  s.q = m + input_lift.size();
  VectorX x_aug(n * (d + 1)), u(m);
  for (size_t e = 0; e < states.size(); ++e) {
    const long usable = std::max(0L, states[e].rows() - d);
    MatrixX f(s.regressors(), usable);
    for (long k = 0; k < usable; ++k) {
      const long t = k + d;
      // x̃_t = [x_t, x_{t-1}, ..., x_{t-d}], all inside episode e.
      for (int lag = 0; lag <= d; ++lag) x_aug.segment(lag * n, n) = states[e].row(t - lag).transpose();
      if (m > 0) u = inputs[e].row(t).transpose();
      double* col = &f(0, k);
      lift.DoLift(x_aug.data(), nullptr, col);
      for (int i = 0; i < m; ++i) col[s.p + i] = u[i];
      if (input_lift.size() > 0) input_lift.DoLift(x_aug.data(), u.data(), col + s.p + m);
    }
    KOOPCTL_THROW_UNLESS(f.allFinite(), "dictionary: non-finite lifted value in episode " << e);
    s.pairs += std::max(0L, usable - 1);
    s.features.push_back(std::move(f));
  }
  return s;
}

bool OutputMapIsSelection(const ConcatenatedDictionary& lift) {
  for (int i = 0; i < lift.state_dim(); ++i)
    if (lift.StateIndex(i) < 0) return false;
  return true;
}

// C: an exact selection when every state is in the lift, else the least-squares map from the
// lift to the current state over all usable samples (its sums came with the normal equations).
MatrixX FitOutputMap(const ConcatenatedDictionary& lift, const internal::NormalSums& sums, std::string* how) {
  const int n = lift.state_dim(), p = lift.size();
  MatrixX C = MatrixX::Zero(n, p);
  if (OutputMapIsSelection(lift)) {
    for (int i = 0; i < n; ++i) C(i, lift.StateIndex(i)) = 1.0;
    *how = "selection";
    return C;
  }
  const MatrixX zz = sums.gram.topLeftCorner(p, p) + sums.zz_last;
  // Complete orthogonal decomposition: a minimum-norm answer even for a redundant lift.
  *how = "least_squares";
  return Eigen::CompleteOrthogonalDecomposition<MatrixX>(zz).solve(sums.zx).transpose();
}

// The fitted spec (k-means centers, scalings) in the config's order, so the model lifts exactly
// as the data was lifted here.
DictionaryList FittedSpec(const DictionaryList& dictionary, const ConcatenatedDictionary& lift,
                          const ConcatenatedDictionary& input_lift) {
  DictionaryList fitted;
  size_t si = 0, ii = 0;
  for (const auto& spec : dictionary.specs) {
    const bool is_input = std::holds_alternative<InputProductSpec>(spec.value);
    fitted.specs.push_back(is_input ? input_lift.items()[ii++]->Spec() : lift.items()[si++]->Spec());
  }
  return fitted;
}

struct Lifts {
  std::vector<std::string> state_names, input_names;
  const Trajectories* data = nullptr;
  bool own_states = false, own_inputs = false;
  std::vector<MatrixX> state_copy, input_copy;  ///< only when the columns are not the data's own
  const std::vector<MatrixX>& states() const { return own_states ? state_copy : data->states; }
  const std::vector<MatrixX>& inputs() const { return own_inputs ? input_copy : data->inputs; }
  DictionaryList dictionary;
  std::shared_ptr<const ConcatenatedDictionary> lift, input_lift;
  int regressors = 0;
  long pairs = 0;
  std::string holds_theta;  ///< why the fit holds all of Θ (empty: it streams)
};

// Selects the columns, builds the dictionaries (fitting data-driven ones) and refuses data too
// small or too large for them, before anything big is allocated.
Lifts Prepare(const Trajectories& data, const IdentifyConfig& config) {
  const std::string& src = config.source;
  Lifts l;
  l.state_names = config.state ? *config.state : data.state_names;
  l.input_names = config.input ? *config.input : data.input_names;
  KOOPCTL_THROW_UNLESS(!l.state_names.empty(), src << ": state: expected at least one state column, got []");
  KOOPCTL_THROW_UNLESS(config.method != Method::kEdmd || l.input_names.empty(),
                       src << ": input: method edmd has no input (use edmdc), got " << l.input_names.size() << " names");
  // The data's own episode matrices when the columns are all of them in order: a copy of 10M
  // samples would cost as much as the data.
  l.data = &data;
  l.own_states = l.state_names != data.state_names;
  l.own_inputs = l.input_names != data.input_names || data.inputs.size() != data.states.size();
  if (l.own_states) l.state_copy = internal::SelectColumns(data, l.state_names, true, src + ": state");
  if (l.own_inputs) l.input_copy = internal::SelectColumns(data, l.input_names, false, src + ": input");
  l.dictionary = config.dictionary;
  if (config.method == Method::kDmd) {
    KOOPCTL_THROW_UNLESS(l.dictionary.specs.size() == 1 && std::holds_alternative<IdentitySpec>(l.dictionary.specs[0].value),
                         src << ": dictionary: method dmd lifts with the identity only, got "
                             << DictionaryList::ToJson(l.dictionary).dump());
  }
  DictionaryContext context;
  context.state_names = l.state_names;
  context.input_names = l.input_names;
  context.data = &l.states();
  context.seed = config.seed;
  context.where = src + ": dictionary";
  BuildModelDictionaries(l.dictionary, context, &l.lift, &l.input_lift);
  KOOPCTL_THROW_UNLESS(config.method == Method::kEdmdc || l.input_lift->size() == 0,
                       src << ": dictionary: input_product needs method edmdc, got " << ToString(config.method));
  l.regressors = l.lift->size() + static_cast<int>(l.input_names.size()) + l.input_lift->size();
  // A solve that needs all of Θ holds it (and its copies); the others stream it in chunks and
  // hold the partial normal equations of a wave and a chunk per thread.
  double per_entry = 0;
  l.holds_theta = internal::NeedsAllOfTheta(config, &per_entry);
  const int r = l.regressors, p = l.lift->size();
  std::ostringstream what;
  double bytes = 0;
  if (!l.holds_theta.empty()) {
    bytes = static_cast<double>(data.samples()) * r * per_entry;
    what << r << " regressors x " << data.samples() << " samples (all of Θ, for " << l.holds_theta << ")";
  } else {
    long chunks = 0;
    for (const auto& e : l.states())
      chunks += (std::max(1L, e.rows() - l.lift->delay() - 1) + internal::kChunkPairs - 1) / internal::kChunkPairs;
    const long wave = std::min(chunks, internal::LiftedPairs::WaveFor(r, p));
    const double partial = static_cast<double>(r) * (r + p + 1) + (OutputMapIsSelection(*l.lift) ? 0.0 : p * (p + 4.0));
    bytes = 8.0 * ((static_cast<double>(wave) + 1) * partial +
                   tbb::this_task_arena::max_concurrency() * static_cast<double>(r) * (internal::kChunkPairs + 1));
    what << r << " regressors streamed in chunks of " << internal::kChunkPairs << " pairs (" << wave
         << " partial normal equations and a chunk per thread)";
  }
  const double gib = bytes / (1ULL << 30);
  KOOPCTL_THROW_UNLESS(gib <= config.max_memory_gib, src << ": dictionary: " << what.str() << " would need about " << gib
                                                         << " GiB, above max_memory_gib = " << config.max_memory_gib);
  // Then the process-wide budget (core/resources.hpp), which is lower on a small machine.
  CheckMemory(bytes, src + ": dictionary", what.str());
  for (const auto& e : l.states()) l.pairs += std::max(0L, e.rows() - l.lift->delay() - 1);
  KOOPCTL_THROW_UNLESS(l.pairs >= l.regressors,
                       src << ": dictionary: " << l.pairs << " snapshot pairs in " << data.source << " for "
                           << l.regressors << " regressors (" << l.lift->size() << " lifted + "
                           << l.regressors - l.lift->size()
                           << " input features): need at least as many pairs as regressors");
  return l;
}

// The one-step solve. A robust loss starts from the closed form and reweights it (IRLS) unless
// loss.method asks for the per-row Levenberg–Marquardt solve; the squared loss on solver ceres is
// the same linear least-squares problem as the closed form, so it is solved as one.
// `s` holds all of Θ when the fit needs it (Prepare's holds_theta), else it is null.
internal::FitOutput Solve(const Snapshots* s, const MatrixX& gram, const MatrixX& cross, long pairs,
                          const IdentifyConfig& config, double lambda_sum, const VectorX& scale) {
  if (config.method == Method::kDmd) return internal::FitDmd(*s, config, lambda_sum);
  const bool robust = config.loss.type != LossType::kSquared;
  if (robust && config.loss.method.value_or(RobustMethod::kIrls) == RobustMethod::kLevenbergMarquardt)
    return internal::FitCeres(*s, config, lambda_sum);
  internal::FitOutput fit = internal::FitClosedForm(gram, cross, pairs, config, lambda_sum, scale, s);
  if (robust) return internal::FitIrls(*s, config, lambda_sum, std::move(fit));
  if (config.solver == SolverType::kCeres) {
    fit.message += " (solver ceres with the squared loss: the same linear least squares, solved in closed form; "
                   "Levenberg-Marquardt would re-form the Gram for every row)";
    fit.summary["routed_to_closed_form"] = true;
  }
  return fit;
}

}  // namespace

std::string IdentifyResult::BriefReport() const {
  std::ostringstream out;
  out << model.method() << ": " << snapshots << " snapshot pairs, " << regressors << " regressors, residual_rms "
      << residual_rms << ", cond " << condition_number << ", rank " << rank << ", "
      << (status == IdentifyStatus::kConverged ? "converged" : "NOT converged") << " (" << message << ")";
  return out.str();
}

std::string IdentifyResult::Summary() const {
  std::ostringstream out;
  out.precision(3);
  out << model.method() << ": " << snapshots << " snapshot pairs, " << regressors << " regressors, rank " << rank
      << " (effective " << effective_rank << "), cond(Θ) " << condition_number;
  if (condition_regularized > 0) out << ", cond(ΘᵀΘ/N + λI) " << condition_regularized;
  out << ", λ " << lambda << " per sample\n  solve: " << message << ", "
      << (status == IdentifyStatus::kConverged ? "converged" : "NOT converged") << "\n  residual rms per state:";
  for (int i = 0; i < model.state_dim(); ++i) out << " " << model.state_names()[i] << " " << residual_rms_per_state[i];
  out << "\n  time:";
  // In the order the phases run (the JSON object sorts its keys).
  for (const char* phase :
       {"read", "dictionary", "lift", "lift_and_normal_equations", "normal_equations", "solve", "residuals", "diagnostics",
        "model"}) {
    const std::string key = std::string(phase) + "_s";
    std::string label = phase;
    std::replace(label.begin(), label.end(), '_', ' ');
    if (timing.contains(key)) out << " " << label << " " << timing[key].get<double>() << " s,";
  }
  out << " total " << seconds << " s\n";
  return out.str();
}

IdentifyResult Identify(const Trajectories& data, const IdentifyConfig& config, bool distributed) {
  // Distributed, each phase that can fail runs checked (core/dist.hpp), so a failure on one rank
  // is every rank's before any waits on it in a collective sum.
  auto phase_checked = [distributed](auto&& work) {
    if (distributed) {
      dist::Checked(work);
    } else {
      work();
    }
  };
  const auto start = std::chrono::steady_clock::now();
  auto phase = start;
  auto lap = [&phase] {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - phase).count();
    phase = now;
    return s;
  };
  nlohmann::json timing;
  std::optional<Lifts> prepared;
  // Θ in memory only for the fits that need all of it; the rest lift it chunk by chunk, once for
  // the normal equations and once for the residuals.
  std::optional<Snapshots> s;
  std::optional<internal::LiftedPairs> pairs_source;
  phase_checked([&] {
    config.Validate();
    data.Validate();
    prepared.emplace(Prepare(data, config));
    const Lifts& l = *prepared;
    timing["dictionary_s"] = lap();
    if (!l.holds_theta.empty()) {
      s = Lift(*l.lift, *l.input_lift, l.states(), l.inputs());
      KOOPCTL_DEMAND(s->pairs == l.pairs);
      timing["lift_s"] = lap();
      pairs_source.emplace(*s, l.states(), l.lift->delay());
    } else {
      pairs_source.emplace(*l.lift, *l.input_lift, l.states(), l.inputs());
      // Only the streamed sums are split: a fit on all of Θ runs whole on every rank.
      pairs_source->set_distributed(distributed);
    }
  });
  const Lifts& l = *prepared;
  const internal::LiftedPairs& data_pairs = *pairs_source;
  KOOPCTL_DEMAND(data_pairs.pairs() == l.pairs);
  // Every phase from here on does the same on every rank (the sums come back whole on each), so
  // a failure is every rank's; checked only so that one rank reports it.
  internal::NormalSums sums;
  phase_checked([&] { sums = internal::NormalEquations(data_pairs, !OutputMapIsSelection(*l.lift)); });
  const MatrixX& gram = sums.gram;
  const MatrixX& cross = sums.cross;
  // Streaming lifts while it sums: one phase.
  timing[s ? "normal_equations_s" : "lift_and_normal_equations_s"] = lap();
  const long n_pairs = data_pairs.pairs();
  const int p = data_pairs.p(), q = data_pairs.q();
  const double lambda_sum = config.AbsoluteLambda(n_pairs);
  VectorX scale;
  internal::FitOutput fit;
  std::string c_how;
  MatrixX C;
  phase_checked([&] {
    if (config.scale == Scaling::kStandardize) scale = internal::RegressorScales(sums.sum, gram, n_pairs);
    fit = Solve(s ? &*s : nullptr, gram, cross, n_pairs, config, lambda_sum, scale);
    C = FitOutputMap(*l.lift, sums, &c_how);
    if (config.multi_step() || config.stability) {
      const VectorX d = scale.size() ? scale : VectorX(VectorX::Ones(data_pairs.regressors()));
      internal::FitForControl(
          {*s, gram, cross, config, lambda_sum, d, l.states(), l.lift->delay(), C, l.input_lift.get()}, &fit);
    }
  });
  timing["solve_s"] = lap();
  double sse = 0;
  VectorX sse_state;
  double bound = 0;
  std::string residuals_how;
  phase_checked([&] {
    // From the sums when rounding cannot spoil them, else a second pass over the pairs.
    const long chunks = static_cast<long>(data_pairs.chunks().size());
    std::ostringstream how;
    how.precision(2);
    if (internal::ResidualsFromSums(sums, fit.W, C, chunks, &sse, &sse_state, &bound)) {
      how << "from the normal equations, |z₊|² - 2 tr(WᵀΘᵀZ₊) + tr(WᵀΘᵀΘW) (rounding bound " << bound
          << " of each sum)";
    } else {
      internal::Residuals(data_pairs, fit.W, C, &sse, &sse_state);
      how << "a second pass over the pairs (from the normal equations the rounding bound would be " << bound
          << " of a sum, above " << internal::kResidualShortcutError << ")";
    }
    residuals_how = how.str();
  });
  timing["residuals_s"] = lap();
  Eigen::SelfAdjointEigenSolver<MatrixX> eig(gram, Eigen::EigenvaluesOnly);
  const VectorX ev = eig.eigenvalues().cwiseMax(0.0);
  const double cond = ev[0] > 0 ? std::sqrt(ev[ev.size() - 1] / ev[0]) : INFINITY;
  const int numerical_rank = static_cast<int>((ev.array() > ev[ev.size() - 1] * 1e-14 * l.regressors).count());
  timing["diagnostics_s"] = lap();

  const double pairs = static_cast<double>(std::max(1L, n_pairs));
  const VectorX residual_state = (sse_state / pairs).cwiseSqrt();
  nlohmann::json fit_json = {
      {"snapshots", n_pairs},
      {"regressors", l.regressors},
      {"residual_rms", std::sqrt(sse / pairs)},
      {"residual_rms_per_state", nlohmann::json(schema::VectorToJson(residual_state))},
      // JSON has no infinity: a rank-deficient Θ says so instead.
      {std::isfinite(cond) ? "condition_number" : "rank_deficient",
       std::isfinite(cond) ? nlohmann::json(cond) : nlohmann::json(true)},
      {"rank", config.method == Method::kDmd ? fit.rank : numerical_rank},
      {"effective_rank", fit.rank},
      {"lambda", lambda_sum / pairs},
      {"lambda_absolute", lambda_sum},
      {"loss", nlohmann::json(schema::Write(config.loss))},
      {"regularization", nlohmann::json(schema::Write(config.regularization))},
      {"solver", config.method == Method::kDmd ? "svd" : ToString(config.solver)},
      {"output_map", c_how},
      {"residuals", residuals_how},
      {"message", fit.message},
      {"solver_summary", fit.summary},
      {"seed", config.seed},
      {"source", data.source},
      {"time", data.time},
  };
  if (!fit.factorization.empty()) fit_json["factorization"] = fit.factorization;
  if (fit.summary.contains("factorization_reason")) fit_json["factorization_reason"] = fit.summary["factorization_reason"];
  fit_json["theta"] = l.holds_theta.empty()
                          ? "streamed in chunks of " + std::to_string(internal::kChunkPairs) + " pairs"
                          : "held in memory: " + l.holds_theta;
  // The fits for control, where they ran (a one-step model's fit stays as it was).
  for (const char* key : {"multi_step", "stability", "one_step_residual_ratio"})
    if (fit.summary.contains(key)) fit_json[key] = fit.summary[key];
  if (std::isfinite(fit.condition_regularized) && fit.condition_regularized > 0)
    fit_json["condition_number_regularized"] = fit.condition_regularized;
  if (scale.size())
    fit_json["scale"] = {{"type", "standardize"}, {"factors", nlohmann::json(schema::VectorToJson(scale))},
                         {"note", "A and B are in original units: the factors are already folded back"}};
  MatrixX A = fit.W.topRows(p).transpose(), B = fit.W.bottomRows(q).transpose();
  std::optional<IdentifyResult> made;
  phase_checked([&] {
    made.emplace(KoopmanModel(config.method, data.dt, l.state_names, l.input_names,
                              FittedSpec(l.dictionary, *l.lift, *l.input_lift), std::move(A), std::move(B), std::move(C),
                              std::move(fit_json), config.source));
  });
  IdentifyResult& out = *made;
  timing["model_s"] = lap();  // spectrum and generator (matrix logarithm)
  out.status = fit.converged ? IdentifyStatus::kConverged : IdentifyStatus::kNoConvergence;
  out.message = fit.message;
  out.snapshots = n_pairs;
  out.regressors = l.regressors;
  out.residual_rms = std::sqrt(sse / pairs);
  out.residual_rms_per_state = residual_state;
  out.condition_number = cond;
  out.condition_regularized = fit.condition_regularized;
  out.rank = out.model.fit()["rank"].get<int>();
  out.effective_rank = fit.rank;
  out.lambda = lambda_sum / pairs;
  out.timing = timing;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return std::move(out);
}

}  // namespace koopctl::koopman
