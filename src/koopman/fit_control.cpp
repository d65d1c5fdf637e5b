// The fits for control, after the closed-form one-step fit (fit.hpp FitForControl): the multi-step
// objective and the stability constraint, through L-BFGS in Ceres (fit_lbfgs.hpp).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "fit.hpp"
#include "fit_lbfgs.hpp"
#include "fit_stability.hpp"
#include "koopctl/core/error.hpp"
#include "koopctl/koopman/dictionary.hpp"

namespace koopctl::koopman::internal {
namespace {

// The start of the parametrized fit sits this far inside ρ: K = ρ M (I + MᵀM)^(-1/2) reaches ρ
// only as |M| → ∞, so a start on the boundary has no finite parameters.
constexpr double kStartMargin = 1e-3;

// Σ_k |z₊ - Wᵀθ|² over all pairs, directly (identify.cpp's Residuals, without the state split).
double LiftedSse(const Snapshots& s, const MatrixX& W) {
  double sse = 0;
  const MatrixX Wt = W.transpose();
  for (const auto& f : s.features)
    if (f.cols() > 1) sse += (f.block(0, 1, s.p, f.cols() - 1) - Wt * f.leftCols(f.cols() - 1)).squaredNorm();
  return sse;
}

MatrixX Stack(const MatrixX& A, const MatrixX& B) {
  MatrixX W(A.cols() + B.cols(), A.rows());
  W << A.transpose(), B.transpose();
  return W;
}

VectorX StateVariance(const std::vector<MatrixX>& states) {
  const long n = states.empty() ? 0 : states[0].cols();
  VectorX sum = VectorX::Zero(n), sum2 = VectorX::Zero(n);
  long samples = 0;
  for (const auto& X : states) sum += X.colwise().sum().transpose(), sum2 += X.colwise().squaredNorm().transpose(),
                                samples += X.rows();
  const VectorX mean = sum / static_cast<double>(std::max(1L, samples));
  return (sum2 / static_cast<double>(std::max(1L, samples)) - mean.cwiseAbs2()).cwiseMax(0.0);
}

void RequireHorizon(const ControlFitInput& in) {
  const int H = in.config.horizon_steps();
  for (size_t e = 0; e < in.states.size(); ++e) {
    const long steps = in.states[e].rows() - in.delay - 1;
    KOOPCTL_THROW_UNLESS(H <= steps, in.config.source << ": horizon: " << H << " steps is longer than the shortest "
                                                      << "episode (episode " << e << ": " << in.states[e].rows()
                                                      << " samples, " << steps << " steps after delay " << in.delay
                                                      << ")");
  }
}

// Minimizes `objective` from (A, B) in place, free or stable; returns the solver's report.
LbfgsReport Minimize(const FitObjective& objective, const ControlFitInput& in, bool stable, MatrixX* A, MatrixX* B) {
  const int p = in.s.p, q = in.s.q;
  const LbfgsOptions options = in.config.lbfgs_options();
  if (stable) {
    StableParametrization f(&objective, in.d, p, q, in.config.stability->max_spectral_radius);
    std::vector<double> x = f.FromModel(*A, *B);
    const LbfgsReport r = MinimizeLbfgs(&f, &x, options, in.config.source);
    f.ToModel(x.data(), A, B);
    return r;
  }
  FreeParametrization f(&objective, in.d, p, q);
  std::vector<double> x = f.FromModel(*A, *B);
  const LbfgsReport r = MinimizeLbfgs(&f, &x, options, in.config.source);
  f.ToModel(x.data(), A, B);
  return r;
}

// The multi-step fit from (A, B); with stability "parametrized" under the stable map.
nlohmann::json FitMultiStep(const ControlFitInput& in, MatrixX* A, MatrixX* B, bool* converged) {
  const IdentifyConfig& c = in.config;
  const int H = c.horizon_steps();
  const double lambda = in.lambda_sum / static_cast<double>(std::max(1L, in.s.pairs));
  const bool fed_back = in.input_lift && in.input_lift->size() > 0;
  // The objective over the first `h` steps of the horizon (h < H only to reach H, see below).
  const auto objective_at = [&](int h, MatrixX weights) {
    return MultiStepObjective(in.s, in.states, in.delay, MakeWindows(in.s, h, c.window_stride()), in.C,
                              std::move(weights), in.d, lambda, in.input_lift);
  };
  MultiStepObjective objective = objective_at(H, MatrixX::Ones(H, in.C.rows()));
  nlohmann::json j = {{"horizon", H}, {"stride", c.window_stride()},
                      {"weighting", ToString(c.horizon_weighting())}, {"windows", objective.windows()},
                      {"input_features", fed_back ? "from the predicted state (as validate)" : "recorded"}};
  const MatrixX weights = HorizonWeights(objective.HorizonMse(*A, *B), StateVariance(in.states), c.horizon_weighting());
  objective.set_weights(weights);
  const bool stable = c.stability && c.stability->method == StabilityMethod::kParametrized;
  const double rho = c.stability ? c.stability->max_spectral_radius : 0;
  double cost = 0;
  // A one-step model whose rollouts overflow cannot start L-BFGS: start from it clipped to ρ = 1
  // (or inside the constraint), with B refitted in closed form.
  const bool overflow = !objective.Evaluate(*A, *B, &cost, nullptr, nullptr);
  const double start_rho = stable ? rho * (1 - kStartMargin) : overflow ? 1.0 : INFINITY;
  if (SpectralRadius(*A) > start_rho) {
    *A = ClipEigenvalues(*A, start_rho);
    *B = RefitB(*A, in.gram, in.cross, in.d, in.lambda_sum, in.s.p);
    j["start"] = "closed form with eigenvalues clipped to " + std::to_string(start_rho) + ", B refitted";
  } else {
    j["start"] = "closed form";
  }
  // With fed-back input features ρ(A) does not bound the rollout, and the start may still
  // overflow within H. Then the horizon is reached by continuation: fit the longest h at which
  // the start's rollouts stay finite (halving from H), then double h from each fit, halving the
  // step back where the previous fit overflows at the next h.
  int h = H, done = 0;
  while (h > 1 && !objective_at(h, weights.topRows(h)).Evaluate(*A, *B, &cost, nullptr, nullptr)) h /= 2;
  nlohmann::json stages = nlohmann::json::array();
  LbfgsReport r;
  while (true) {
    const MultiStepObjective stage = objective_at(h, weights.topRows(h));
    r = Minimize(stage, in, stable, A, B);
    done = h;
    if (h < H) stages.push_back({{"horizon", h}, {"lbfgs", r.ToJson()}});
    if (h == H) break;
    int next = std::min(2 * h, H);
    while (next > done + 1 && !objective_at(next, weights.topRows(next)).Evaluate(*A, *B, &cost, nullptr, nullptr))
      next = done + (next - done) / 2;
    if (!objective_at(next, weights.topRows(next)).Evaluate(*A, *B, &cost, nullptr, nullptr))
      throw RunError(c.source + ": multi_step: the fitted model's rollouts overflow at " + std::to_string(next) +
                     " steps (fitted up to " + std::to_string(done) + " of horizon " + std::to_string(H) + ")");
    h = next;
  }
  if (!stages.empty()) j["continuation"] = std::move(stages);
  j["lbfgs"] = r.ToJson();
  *converged = r.converged;
  return j;
}

// The one-step fit under the stability constraint, from the closed form (A, B) in place.
nlohmann::json FitStableOneStep(const ControlFitInput& in, const MatrixX& W, MatrixX* A, MatrixX* B,
                                bool* converged) {
  const StabilityOptions& st = *in.config.stability;
  const bool project = st.method == StabilityMethod::kProject;
  nlohmann::json j;
  if (SpectralRadius(*A) <= st.max_spectral_radius) {
    // The unconstrained optimum is feasible, hence the constrained optimum.
    j["active"] = false;
    return j;
  }
  j["active"] = true;
  *A = ClipEigenvalues(*A, st.max_spectral_radius * (project ? 1 : 1 - kStartMargin));
  *B = RefitB(*A, in.gram, in.cross, in.d, in.lambda_sum, in.s.p);
  if (project) return j;
  const double n = static_cast<double>(std::max(1L, in.s.pairs)), lambda = in.lambda_sum / n;
  MatrixX q = in.gram / n;
  q.diagonal() += lambda * in.d.cwiseAbs2();
  const double j_star = LiftedSse(in.s, W) / n +
                        Ridge(W.topRows(in.s.p).transpose(), W.bottomRows(in.s.q).transpose(), in.d, lambda, nullptr,
                              nullptr);
  const OneStepObjective objective(q, W, j_star, in.s.p);
  const LbfgsReport r = Minimize(objective, in, true, A, B);
  j["lbfgs"] = r.ToJson();
  *converged = r.converged;
  return j;
}

}  // namespace

void FitForControl(const ControlFitInput& in, FitOutput* fit) {
  const IdentifyConfig& c = in.config;
  const int p = in.s.p;
  if (c.multi_step()) RequireHorizon(in);
  const MatrixX W0 = fit->W;
  MatrixX A = W0.topRows(p).transpose(), B = W0.bottomRows(in.s.q).transpose();
  const double rho0 = SpectralRadius(A);
  bool converged = true;
  std::ostringstream msg;
  msg << fit->message << "; then ";
  if (c.multi_step()) {
    fit->summary["multi_step"] = FitMultiStep(in, &A, &B, &converged);
    if (c.stability && c.stability->method == StabilityMethod::kProject) A = ClipEigenvalues(A, c.stability->max_spectral_radius);
    const auto& r = fit->summary["multi_step"]["lbfgs"];
    msg << "multi-step L-BFGS, H " << c.horizon_steps() << ", " << r["iterations"].get<int>() << " iterations, "
        << "objective " << r["initial_objective"].get<double>() << " -> " << r["final_objective"].get<double>() << " ("
        << r["termination"].get<std::string>() << ")";
  }
  if (c.stability) {
    nlohmann::json st = c.multi_step() ? nlohmann::json{{"active", true}} : FitStableOneStep(in, W0, &A, &B, &converged);
    const double rho = c.stability->max_spectral_radius;
    // ρ(K) < ρ holds exactly; forming S K S⁻¹ rounds. A last scaling keeps the bound to rounding.
    if (SpectralRadius(A) > rho) A *= rho / SpectralRadius(A), st["rescaled"] = true;
    st["max_spectral_radius"] = rho;
    st["method"] = ToString(c.stability->method);
    st["spectral_radius_unconstrained"] = rho0;
    st["spectral_radius"] = SpectralRadius(A);
    if (!c.multi_step()) msg << "stability (" << (st["active"].get<bool>() ? "active" : "inactive") << ")";
    fit->summary["stability"] = std::move(st);
  }
  fit->W = Stack(A, B);
  // How much the one-step (lifted) residual grew against the closed form.
  fit->summary["one_step_residual_ratio"] = std::sqrt(LiftedSse(in.s, fit->W) / std::max(1e-300, LiftedSse(in.s, W0)));
  fit->converged = fit->converged && converged;
  if (c.stability && c.multi_step()) msg << ", under stability";
  fit->message = msg.str();
}

}  // namespace koopctl::koopman::internal
