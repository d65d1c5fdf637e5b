#pragma once
// Sum-of-exponentials compression of the Grünwald–Letnikov weights (the model behind kFast).
//
// For a > -1, a != 0 and k > a, with c = -sin(πa)/π (Beta integral, then x = e^-s):
//
//     w_k = Γ(k-a) / (Γ(-a) Γ(k+1)) = c ∫_0^1 x^(k-a-1) (1-x)^a dx
//         = c ∫_0^∞ e^(-s k) e^(s a) (1 - e^-s)^a ds,                               (1)
//
// a Laplace transform in k. A quadrature of (1) with nodes s_j and weights θ_j gives
// w_k ≈ Σ_j θ_j e^(-s_j k). For k in [K0, N] (K0 = window, N = max_samples) the rule is
//  - Gauss–Jacobi with weight s^a on [0, 1/N], where e^(-s k) is smooth (s k <= 1) and the factor
//    s^a of (1 - e^-s)^a is the only singularity;
//  - Gauss–Legendre on panels of ~3 e-folds in y = ln s from ln(1/N) to ln s_hi, where s_hi makes
//    e^(-s_hi (K0 - a)) negligible against the tolerance (the integrand is analytic in y and the
//    relevant s span ~ln(N/K0) e-folds, so the node count grows like log N log(1/tol)).
// This follows Jiang, Zhang, Zhang & Zhang, Commun. Comput. Phys. 21 (2017) 650–678 (Gauss–Jacobi
// near 0, Gauss–Legendre on geometric panels), applied to the discrete GL weights instead of the
// continuous Caputo kernel.
//
// Contract of CompressGlWeights: the returned rule's weights ŵ_k = Σ_j rho_j (1 - sigma_j)^(k-K0)
// (exactly what FastOperator evaluates) are compared with the recurrence weights at every k in
// [K0, 4096] and at a geometric sample (step k/512) up to min(N, kCheckCap); nodes are added until
// the measured max relative error `weight_error` is <= tolerance. Past kCheckCap the bound rests
// on the construction (the lower panel scales with 1/N). Throws InputError naming `tolerance` if
// it cannot be met. Results are cached per (order, tolerance, N, K0): building one costs a few ms.

#include <memory>
#include <vector>

namespace koopctl::fractional {

struct GlSoe {
  double order = 0.0;
  int window = 0;              // K0: weights w_0..w_{K0-1} are applied exactly
  long max_samples = 0;        // N
  std::vector<double> sigma;   // 1 - r_j = -expm1(-s_j), stored directly: r_j ≈ 1 loses digits
  std::vector<double> rho;     // θ_j r_j^K0
  double weight_error = 0.0;   // measured max_k |ŵ_k - w_k| / |w_k|
  long checked_up_to = 0;      // largest k compared with the recurrence
  int jacobi_nodes = 0;
  int legendre_nodes_per_panel = 0;
};

inline constexpr long kCheckCap = 1L << 20;

/// Gauss–Jacobi rule for ∫_{-1}^{1} (1+x)^beta p(x) dx (beta > -1; beta = 0 is Gauss–Legendre) by
/// Golub–Welsch: nodes are the eigenvalues of the Jacobi matrix (Eigen's symmetric solver).
void GaussJacobi(int n, double beta, std::vector<double>& nodes, std::vector<double>& weights);

/// See the file comment. order in (-1, 0) ∪ (0, 1), tolerance in [1e-14, 1e-2], window >= 2.
std::shared_ptr<const GlSoe> CompressGlWeights(double order, double tolerance, long max_samples,
                                               int window);

}  // namespace koopctl::fractional
