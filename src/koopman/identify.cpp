#include "koopctl/koopman/identify.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "data_select.hpp"
#include "fit.hpp"
#include "json_util.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/koopman/dictionaries/concatenation.hpp"

namespace koopctl::koopman {
namespace {

using internal::Snapshots;

// Bytes the fit will hold per regressor entry (the lifted data itself, plus the stacked copy or
// the dense Jacobian of a per-row Ceres problem).
double MemoryFactor(const IdentifyConfig& config) {
  if (config.method == Method::kDmd) return 3.0;  // Θ, stacked copy, U
  if (config.solver == SolverType::kCeres) return 2.5;  // features, dense Jacobian, block overhead
  return config.factorization == "qr" ? 2.0 : 1.0;
}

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

// C: an exact selection when every state is in the lift, else the least-squares map from the
// lift to the current state over all usable samples.
MatrixX FitOutputMap(const ConcatenatedDictionary& lift, const Snapshots& s, const std::vector<MatrixX>& states,
                     std::string* how) {
  const int n = lift.state_dim(), p = s.p;
  MatrixX C = MatrixX::Zero(n, p);
  bool exact = true;
  for (int i = 0; i < n; ++i) {
    const int j = lift.StateIndex(i);
    if (j < 0) exact = false;
    else C(i, j) = 1.0;
  }
  if (exact) {
    *how = "selection";
    return C;
  }
  MatrixX zz = MatrixX::Zero(p, p), zx = MatrixX::Zero(p, n);
  for (size_t e = 0; e < states.size(); ++e) {
    const auto z = s.features[e].topRows(p);
    zz.selfadjointView<Eigen::Lower>().rankUpdate(z);
    zx.noalias() += z * states[e].bottomRows(z.cols());
  }
  zz = zz.selfadjointView<Eigen::Lower>();
  // Complete orthogonal decomposition: a minimum-norm answer even for a redundant lift.
  *how = "least_squares";
  return Eigen::CompleteOrthogonalDecomposition<MatrixX>(zz).solve(zx).transpose();
}

}  // namespace

std::string IdentifyResult::BriefReport() const {
  std::ostringstream out;
  out << model.method() << ": " << snapshots << " snapshot pairs, " << regressors << " regressors, residual_rms "
      << residual_rms << ", cond " << condition_number << ", rank " << rank << ", "
      << (status == IdentifyStatus::kConverged ? "converged" : "NOT converged") << " (" << message << ")";
  return out.str();
}

IdentifyResult Identify(const Trajectories& data, const IdentifyConfig& config) {
  const auto start = std::chrono::steady_clock::now();
  auto seconds_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  nlohmann::json timing;
  config.Validate();
  data.Validate();
  const std::string& src = config.source;
  const std::vector<std::string> state_names = config.state ? *config.state : data.state_names;
  const std::vector<std::string> input_names = config.input ? *config.input : data.input_names;
  KOOPCTL_THROW_UNLESS(!state_names.empty(), src << ": state: expected at least one state column, got []");
  KOOPCTL_THROW_UNLESS(config.method != Method::kEdmd || input_names.empty(),
                       src << ": input: method edmd has no input (use edmdc), got " << input_names.size() << " names");
  const auto states = internal::SelectColumns(data, state_names, true, src + ": state");
  const auto inputs = internal::SelectColumns(data, input_names, false, src + ": input");

  nlohmann::json dictionary = config.dictionary;
  if (config.method == Method::kDmd) {
    KOOPCTL_THROW_UNLESS(dictionary.size() == 1 && dictionary[0].value("type", "") == "identity",
                         src << ": dictionary: method dmd lifts with the identity only, got " << dictionary.dump());
  }
  DictionaryContext context;
  context.state_names = state_names;
  context.input_names = input_names;
  context.data = &states;
  context.seed = config.seed;
  context.where = src + ": dictionary";
  std::shared_ptr<const ConcatenatedDictionary> lift, input_lift;
  BuildModelDictionaries(dictionary, context, &lift, &input_lift);
  KOOPCTL_THROW_UNLESS(config.method == Method::kEdmdc || input_lift->size() == 0,
                       src << ": dictionary: input_product needs method edmdc, got " << ToString(config.method));

  // Refuse before allocating: the lifted data is samples x regressors doubles.
  const int regressors = lift->size() + static_cast<int>(input_names.size()) + input_lift->size();
  const double gib = 8.0 * static_cast<double>(data.samples()) * regressors * MemoryFactor(config) / (1ULL << 30);
  KOOPCTL_THROW_UNLESS(gib <= config.max_memory_gib,
                       src << ": dictionary: " << regressors << " regressors x " << data.samples()
                           << " samples would need about " << gib << " GiB, above max_memory_gib = "
                           << config.max_memory_gib);
  long pairs_expected = 0;
  for (const auto& e : states) pairs_expected += std::max(0L, e.rows() - lift->delay() - 1);
  KOOPCTL_THROW_UNLESS(pairs_expected >= regressors,
                       src << ": dictionary: " << pairs_expected << " snapshot pairs in " << data.source << " for "
                           << regressors << " regressors (" << lift->size() << " lifted + " << regressors - lift->size()
                           << " input features): need at least as many pairs as regressors");

  auto phase = std::chrono::steady_clock::now();
  Snapshots s = Lift(*lift, *input_lift, states, inputs);
  timing["lift_s"] = seconds_since(phase);
  phase = std::chrono::steady_clock::now();
  KOOPCTL_DEMAND(s.pairs == pairs_expected);
  MatrixX gram, cross;
  internal::NormalEquations(s, &gram, &cross);
  timing["normal_equations_s"] = seconds_since(phase);
  phase = std::chrono::steady_clock::now();
  internal::FitOutput fit = config.method == Method::kDmd        ? internal::FitDmd(s, config)
                            : config.solver == SolverType::kCeres ? internal::FitCeres(s, config)
                                                                  : internal::FitClosedForm(s, gram, cross, config);
  std::string c_how;
  timing["solve_s"] = seconds_since(phase);
  phase = std::chrono::steady_clock::now();
  MatrixX C = FitOutputMap(*lift, s, states, &c_how);

  // The residual computed directly (the normal-equation shortcut |Y|² - 2 tr(W^T H) + ... loses
  // everything to cancellation when the fit is exact), in column chunks to bound the temporary.
  double sse = 0;
  const MatrixX Wt = fit.W.transpose();
  for (const auto& f : s.features) {
    constexpr long kChunk = 4096;
    for (long k0 = 0; k0 + 1 < f.cols(); k0 += kChunk) {
      const long t = std::min(kChunk, f.cols() - 1 - k0);
      sse += (f.block(0, k0 + 1, s.p, t) - Wt * f.middleCols(k0, t)).squaredNorm();
    }
  }
  Eigen::SelfAdjointEigenSolver<MatrixX> eig(gram, Eigen::EigenvaluesOnly);
  const VectorX ev = eig.eigenvalues().cwiseMax(0.0);
  const double cond = ev[0] > 0 ? std::sqrt(ev[ev.size() - 1] / ev[0]) : INFINITY;
  const int numerical_rank = static_cast<int>((ev.array() > ev[ev.size() - 1] * 1e-14 * regressors).count());

  MatrixX A = fit.W.topRows(s.p).transpose(), B = fit.W.bottomRows(s.q).transpose();
  // The fitted spec (k-means centers, scalings) in the config's order, so the model lifts exactly
  // as the data was lifted here.
  nlohmann::json items = nlohmann::json::array();
  {
    size_t si = 0, ii = 0;
    for (const auto& spec : dictionary) {
      const bool is_input = spec.value("type", "") == "input_product";
      items.push_back(is_input ? input_lift->items()[ii++]->ToJson() : lift->items()[si++]->ToJson());
    }
  }
  timing["output_map_and_diagnostics_s"] = seconds_since(phase);
  phase = std::chrono::steady_clock::now();
  IdentifyResult out(KoopmanModel(ToString(config.method), data.dt, state_names, input_names,
                                  nlohmann::json{{"type", "concatenation"}, {"items", items}}, std::move(A),
                                  std::move(B), std::move(C),
                                  nlohmann::json{{"snapshots", s.pairs},
                                                 {"regressors", regressors},
                                                 {"residual_rms", std::sqrt(sse / std::max(1L, s.pairs))},
                                                 // JSON has no infinity: a rank-deficient Θ says so instead.
                                                 {std::isfinite(cond) ? "condition_number" : "rank_deficient",
                                                  std::isfinite(cond) ? nlohmann::json(cond) : nlohmann::json(true)},
                                                 {"rank", config.method == Method::kDmd ? fit.rank : numerical_rank},
                                                 {"lambda", config.lambda},
                                                 {"loss", config.ToJson()["loss"]},
                                                 {"regularization", config.ToJson()["regularization"]},
                                                 {"solver", config.method == Method::kDmd ? "svd" : config.ToJson()["solver"]},
                                                 {"output_map", c_how},
                                                 {"message", fit.message},
                                                 {"solver_summary", fit.summary},
                                                 {"seed", config.seed},
                                                 {"source", data.source}},
                                  src));
  out.status = fit.converged ? IdentifyStatus::kConverged : IdentifyStatus::kNoConvergence;
  out.message = fit.message;
  out.snapshots = s.pairs;
  out.regressors = regressors;
  out.residual_rms = out.model.fit()["residual_rms"].get<double>();
  out.condition_number = cond;
  out.rank = out.model.fit()["rank"].get<int>();
  timing["model_s"] = seconds_since(phase);  // spectrum and generator (matrix logarithm)
  out.timing = timing;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace koopctl::koopman
