#pragma once
// Internal: the fits of [A B] that go through Ceres' GradientProblemSolver (L-BFGS): the
// multi-step prediction error and the stability-constrained parametrization. An Objective gives a
// smooth cost of (A, B) and its gradient; a Parametrization maps the solver's parameter vector to
// (A, B) and pulls the gradient back (the chain rule), so that either objective runs under either
// parametrization.

#include <ceres/first_order_function.h>

#include <nlohmann/json.hpp>

#include <utility>
#include <vector>

#include "fit.hpp"

namespace koopctl::koopman {
class Dictionary;
}  // namespace koopctl::koopman

namespace koopctl::koopman::internal {

/// A smooth cost J(A, B) with its gradient. Evaluate returns false for a non-finite cost (a
/// rollout that overflowed), which the line search treats as a step too long. dA, dB may be null.
class FitObjective {
 public:
  virtual ~FitObjective() = default;
  virtual bool Evaluate(const MatrixX& A, const MatrixX& B, double* cost, MatrixX* dA, MatrixX* dB) const = 0;
};

/// The ridge term λ Σ_j d_j² |column j of [A B]|² (d_j the regressor's standardization factor, or
/// 1): λ |D W|², the penalty of the one-step closed form on its scaled coefficients W̃ = D W.
double Ridge(const MatrixX& A, const MatrixX& B, const VectorX& d, double lambda, MatrixX* dA, MatrixX* dB);

/// The one-step objective (1/N) Σ_k |z_{k+1} - A z_k - B φ_k|² + λ |D W|², written around its
/// unconstrained minimizer W*: J(W) = J* + tr(ΔᵀQΔ), Δ = W - W*, Q = ΘᵀΘ/N + λD². The form has no
/// cancellation between large terms, so the line search sees J - J* to full precision.
class OneStepObjective final : public FitObjective {
 public:
  OneStepObjective(MatrixX q_matrix, MatrixX w_star, double j_star, int p)
      : q_(std::move(q_matrix)), w_star_(std::move(w_star)), j_star_(j_star), p_(p) {}
  bool Evaluate(const MatrixX& A, const MatrixX& B, double* cost, MatrixX* dA, MatrixX* dB) const override;

 private:
  MatrixX q_, w_star_;
  double j_star_;
  int p_;
};

/// The windows of the multi-step fit: every `stride`-th start k (feature column) of every episode
/// with k + H inside it.
struct Windows {
  std::vector<std::pair<int, long>> starts;  ///< (episode, feature column)
  int horizon = 0;
};
Windows MakeWindows(const Snapshots& s, int horizon, int stride);

/// The multi-step objective (config.hpp): (1/(M H)) Σ_m Σ_h Σ_i w_{h,i} (x_{k+h} - C ẑ_{k+h})_i² +
/// λ |D W|², ẑ_0 = z_k = ψ(x̃_k), ẑ_h = A ẑ_{h-1} + B φ_{k+h-1}. The windows are batched as the
/// columns of one matrix per chunk (each step one matrix product); the gradient is the adjoint of
/// the rollout: Λ_H = G_H, Λ_h = G_h + Aᵀ Λ_{h+1} with G_h = ∂J/∂ẑ_h = -(2/(MH)) Cᵀ (w_h ∘ E_h), and
/// ∂J/∂A = Σ_h Λ_h ẑ_{h-1}ᵀ, ∂J/∂B = Σ_h Λ_h φ_{k+h-1}ᵀ. Chunks run on oneTBB and are summed in
/// their fixed order, so the result is the same bits for any thread count.
///
/// With an input lift ψ_u (input_product terms), φ is rolled forward as validate does: φ_h =
/// [u_{k+h}, ψ_u(C ẑ_h) ⊗ u_{k+h}] from the predicted state, not the recorded one, and the adjoint
/// carries its Jacobian: Λ_h = G_h + (A + B Φ'_h C)ᵀ Λ_{h+1}, Φ'_h = ∂φ/∂x at (C ẑ_h, u_{k+h}),
/// per window (Dictionary::DoJacobian).
class MultiStepObjective final : public FitObjective {
 public:
  /// `states[e]` is episode e's samples x n; `delay` the lift's lags (feature column k is sample
  /// k + delay). `weights` H x n (see HorizonWeights), `d` and `lambda` the ridge term's.
  /// `input_lift` (null or empty: φ as recorded) gives the last input_lift->size() rows of φ; the
  /// rows before them are the recorded inputs u. It must provide DoJacobian.
  MultiStepObjective(const Snapshots& s, const std::vector<MatrixX>& states, int delay, Windows windows, MatrixX C,
                     MatrixX weights, VectorX d, double lambda, const Dictionary* input_lift = nullptr);
  bool Evaluate(const MatrixX& A, const MatrixX& B, double* cost, MatrixX* dA, MatrixX* dB) const override;
  /// Mean over windows of E_h² per horizon and state (H x n): the weights' raw material.
  MatrixX HorizonMse(const MatrixX& A, const MatrixX& B) const;
  long windows() const { return static_cast<long>(windows_.starts.size()); }
  void set_weights(MatrixX weights) { weights_ = std::move(weights); }

 private:
  // One chunk of windows: its weighted sum of squares (unnormalized) and, if asked, the gradient
  // parts; `mse` (H x n, summed E²) if not null.
  double Chunk(long chunk, const MatrixX& A, const MatrixX& B, MatrixX* dA, MatrixX* dB, MatrixX* mse) const;
  // The input-lifted rows of φ (the last r) from the predicted states C z, per column.
  void FeedBack(const MatrixX& z, MatrixX* phi) const;
  // Cᵀ Φ'ᵀ (Bᵀ Λ) per column: the adjoint's path through the fed-back features.
  MatrixX FeedBackAdjoint(const MatrixX& z, const MatrixX& phi, const MatrixX& B, const MatrixX& lambda) const;
  int fed_back() const;
  const Snapshots& s_;
  const std::vector<MatrixX>& states_;
  int delay_;
  Windows windows_;
  MatrixX C_, weights_;
  VectorX d_;
  double lambda_;
  const Dictionary* input_lift_;
  long chunk_ = 1;
};

/// The horizon weights (config.hpp) from the one-step model's MSE (H x n) and the states'
/// variances: a horizon where that model overflows or is worse than the mean counts as uniform.
MatrixX HorizonWeights(const MatrixX& mse, const VectorX& variance, HorizonWeighting weighting);

/// Maps the solver's parameters to (A, B) and pulls gradients back.
class Parametrization : public ceres::FirstOrderFunction {
 public:
  explicit Parametrization(const FitObjective* objective) : objective_(objective) {}
  bool Evaluate(const double* x, double* cost, double* gradient) const final;
  virtual void ToModel(const double* x, MatrixX* A, MatrixX* B) const = 0;

 protected:
  /// (A, B) at x and, given ∂J/∂A and ∂J/∂B, the gradient at x.
  virtual void Pullback(const double* x, const MatrixX& dA, const MatrixX& dB, double* gradient) const = 0;
  const FitObjective* objective_;
};

/// x = [vec(A D_z), vec(B D_φ)]: [A B] in the standardized units, for the line search's sake.
class FreeParametrization final : public Parametrization {
 public:
  FreeParametrization(const FitObjective* objective, VectorX d, int p, int q)
      : Parametrization(objective), d_(std::move(d)), p_(p), q_(q) {}
  int NumParameters() const override { return p_ * (p_ + q_); }
  void ToModel(const double* x, MatrixX* A, MatrixX* B) const override;
  std::vector<double> FromModel(const MatrixX& A, const MatrixX& B) const;

 private:
  void Pullback(const double* x, const MatrixX& dA, const MatrixX& dB, double* gradient) const override;
  VectorX d_;
  int p_, q_;
};

/// x = [vec(S), vec(M), vec(B D_φ)]: A = S K S⁻¹, K = ρ M (I + MᵀM)^(-1/2). The singular values
/// of K are ρ σ/√(1 + σ²) < ρ for the singular values σ of M, so |K|₂ < ρ and ρ(A) = ρ(K) < ρ for
/// every x: stability by construction (the SOC idea of Mamakoukas et al. 2020, with the norm bound
/// put in a smooth map instead of an orthogonal and a contraction factor).
class StableParametrization final : public Parametrization {
 public:
  StableParametrization(const FitObjective* objective, VectorX d, int p, int q, double rho)
      : Parametrization(objective), d_(std::move(d)), p_(p), q_(q), rho_(rho) {}
  int NumParameters() const override { return p_ * (2 * p_ + q_); }
  void ToModel(const double* x, MatrixX* A, MatrixX* B) const override;
  /// Parameters that give (A, B) for ρ(A) < ρ (a discrete Lyapunov solve finds S).
  std::vector<double> FromModel(const MatrixX& A, const MatrixX& B) const;

 private:
  void Pullback(const double* x, const MatrixX& dA, const MatrixX& dB, double* gradient) const override;
  VectorX d_;
  int p_, q_;
  double rho_;
};

/// What one L-BFGS solve reports (into the model's fit).
struct LbfgsReport {
  double initial_cost = 0, final_cost = 0, gradient_max_norm = 0;
  int iterations = 0;
  bool converged = false;
  std::string termination, message;
  nlohmann::json ToJson() const;
};

/// Minimizes `f` from x (in place) with Ceres' GradientProblemSolver (L-BFGS, Wolfe line search).
/// Throws RunError when the start is not finite or Ceres returns an unusable point.
LbfgsReport MinimizeLbfgs(Parametrization* f, std::vector<double>* x, const LbfgsOptions& options,
                          const std::string& where);

/// ρ(A), the largest eigenvalue modulus.
double SpectralRadius(const MatrixX& A);

}  // namespace koopctl::koopman::internal
