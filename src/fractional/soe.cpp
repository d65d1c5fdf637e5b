#include "koopctl/fractional/soe.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <tuple>

#include "koopctl/core/error.hpp"
#include "koopctl/fractional/exact_operator.hpp"

namespace koopctl::fractional {

void GaussJacobi(int n, double beta, std::vector<double>& nodes, std::vector<double>& weights) {
  KOOPCTL_DEMAND(n >= 1 && beta > -1.0);
  // Recurrence coefficients of the orthonormal Jacobi polynomials, alpha = 0 (Golub & Welsch 1969;
  // e.g. Gautschi, Orthogonal Polynomials, Table 1.1).
  Eigen::VectorXd diag(n);
  Eigen::VectorXd sub(std::max(n - 1, 1));
  for (int i = 0; i < n; ++i) {
    const double s = 2.0 * i + beta;
    diag(i) = i == 0 ? beta / (beta + 2.0) : beta * beta / (s * (s + 2.0));
    if (i >= 1) {
      const double num = 4.0 * i * i * (i + beta) * (i + beta);
      sub(i - 1) = std::sqrt(num / (s * s * (s + 1.0) * (s - 1.0)));
    }
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver;
  solver.computeFromTridiagonal(diag, sub.head(n - 1));
  KOOPCTL_DEMAND(solver.info() == Eigen::Success);
  const double mu0 = std::pow(2.0, beta + 1.0) / (beta + 1.0);
  nodes.resize(n);
  weights.resize(n);
  for (int i = 0; i < n; ++i) {
    nodes[i] = solver.eigenvalues()(i);
    const double v0 = solver.eigenvectors()(0, i);
    weights[i] = mu0 * v0 * v0;
  }
}

namespace {

struct Rule {
  std::vector<double> s, theta;
};

// Quadrature of (1) in soe.hpp with nj Jacobi nodes on [0, 1/N] and nl Legendre nodes per panel.
Rule BuildRule(double a, double tolerance, long N, int K0, int nj, int nl) {
  const double c = -std::sin(std::numbers::pi * a) / std::numbers::pi;
  Rule rule;
  std::vector<double> x, wq;
  // Jacobi part: ∫_0^{s_lo} s^a e^{-sk} g(s) ds, g(s) = e^{sa} ((1 - e^-s)/s)^a smooth.
  const double s_lo = 1.0 / static_cast<double>(N);
  GaussJacobi(nj, a, x, wq);
  for (int i = 0; i < nj; ++i) {
    const double s = 0.5 * s_lo * (1.0 + x[i]);
    const double g = std::exp(s * a) * std::pow(-std::expm1(-s) / s, a);
    rule.s.push_back(s);
    rule.theta.push_back(c * std::pow(0.5 * s_lo, a + 1.0) * wq[i] * g);
  }
  // Legendre panels in y = ln s: ds = s dy. Beyond s_hi, e^{-s(K0-a)} is below tolerance * w_K0.
  const double s_hi = (std::log(1.0 / tolerance) + 3.0 + (a + 1.0) * std::log(K0)) / (K0 - a);
  const double y_lo = std::log(s_lo);
  const double y_hi = std::log(std::max(s_hi, 2.0 * s_lo));
  // Panels of ~3 e-folds: measured, this needs ~30% fewer nodes than unit panels at 1e-10.
  constexpr double kPanelWidth = 3.0;
  const int panels = static_cast<int>(std::ceil((y_hi - y_lo) / kPanelWidth));
  const double width = (y_hi - y_lo) / panels;
  GaussJacobi(nl, 0.0, x, wq);
  for (int p = 0; p < panels; ++p) {
    for (int i = 0; i < nl; ++i) {
      const double y = y_lo + width * (p + 0.5 * (1.0 + x[i]));
      const double s = std::exp(y);
      const double f = s * std::exp(s * a) * std::pow(-std::expm1(-s), a);
      rule.s.push_back(s);
      rule.theta.push_back(c * 0.5 * width * wq[i] * f);
    }
  }
  return rule;
}

// Max relative error of ŵ_k = Σ rho_j (1 - sigma_j)^(k-K0) against the recurrence (see soe.hpp).
// Stops at the first k whose error exceeds `give_up` (the rule is rejected then, and the rest of
// the scan would only cost time: it is most of the cost of building a rule).
// `w` holds the recurrence weights w_0..w_k_end at least (built once per order, not per rule).
double MeasureError(const GlSoe& soe, const std::vector<double>& w, long& checked_up_to,
                    double give_up) {
  const long k_end = std::min(soe.max_samples, kCheckCap);
  std::vector<double> log_r(soe.sigma.size());
  for (std::size_t j = 0; j < log_r.size(); ++j) log_r[j] = std::log1p(-soe.sigma[j]);
  double worst = 0.0;
  long k = soe.window;
  checked_up_to = k;
  while (k <= std::max<long>(k_end, soe.window)) {
    const double m = static_cast<double>(k - soe.window);
    double approx = 0.0;
    for (std::size_t j = 0; j < log_r.size(); ++j) approx += soe.rho[j] * std::exp(m * log_r[j]);
    worst = std::max(worst, std::abs(approx - w[k]) / std::abs(w[k]));
    checked_up_to = k;
    if (worst > give_up) break;
    k += std::max<long>(1, k <= 4096 ? 1 : k / 512);
  }
  return worst;
}

std::shared_ptr<const GlSoe> Build(double a, double tolerance, long N, int K0) {
  constexpr int kMaxNodesPerPanel = 40;
  double last_error = 0.0;
  GlWeights exact(a);
  exact.Extend(std::max<long>(std::min(N, kCheckCap) + 1, K0 + 1));
  // Start near what 1e-10 needs and add one node per panel until the measured error passes.
  for (int nl = 8; nl <= kMaxNodesPerPanel; ++nl) {
    // The Jacobi segment sees e^{-sk} with s k <= 1 only: 12 nodes are exact to rounding.
    const int nj = std::min(nl, 12);
    const Rule rule = BuildRule(a, tolerance, N, K0, nj, nl);
    auto soe = std::make_shared<GlSoe>();
    soe->order = a;
    soe->window = K0;
    soe->max_samples = N;
    soe->jacobi_nodes = nj;
    soe->legendre_nodes_per_panel = nl;
    for (std::size_t j = 0; j < rule.s.size(); ++j) {
      const double rho = rule.theta[j] * std::exp(-rule.s[j] * K0);
      if (rho == 0.0) continue;  // underflowed: no k >= K0 sees this node
      soe->sigma.push_back(-std::expm1(-rule.s[j]));
      soe->rho.push_back(rho);
    }
    soe->weight_error = MeasureError(*soe, exact.values(), soe->checked_up_to, tolerance);
    last_error = soe->weight_error;
    if (soe->weight_error <= tolerance) return soe;
  }
  KOOPCTL_THROW("fractional tolerance: cannot compress the weights of order "
                << a << " to " << tolerance << " over " << N << " samples (measured at least "
                << last_error << " with " << kMaxNodesPerPanel << " nodes per panel)");
}

}  // namespace

std::shared_ptr<const GlSoe> CompressGlWeights(double order, double tolerance, long max_samples,
                                               int window) {
  KOOPCTL_THROW_UNLESS(std::isfinite(order) && order > -1.0 && order < 1.0 && order != 0.0,
                       "fractional order: expected a value in (-1, 0) or (0, 1) for the fast "
                       "method, got "
                           << order);
  KOOPCTL_THROW_UNLESS(std::isfinite(tolerance) && tolerance >= 1e-14 && tolerance <= 1e-2,
                       "fractional tolerance: expected a value in [1e-14, 1e-2], got "
                           << tolerance);
  KOOPCTL_THROW_UNLESS(max_samples >= 1,
                       "fractional max_samples: expected >= 1, got " << max_samples);
  KOOPCTL_DEMAND(window >= 2);
  // A rule built for more samples is also valid for fewer; building for at least 2 K0 keeps the
  // panels well defined.
  const long n = std::max<long>(max_samples, 2L * window);
  using Key = std::tuple<double, double, long, int>;
  static std::mutex mutex;
  static std::map<Key, std::shared_ptr<const GlSoe>> cache;
  const Key key{order, tolerance, n, window};
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
  }
  auto soe = Build(order, tolerance, n, window);
  const std::lock_guard<std::mutex> lock(mutex);
  if (cache.size() >= 256) cache.clear();  // a sweep over orders must not grow memory forever
  return cache.emplace(key, std::move(soe)).first->second;
}

}  // namespace koopctl::fractional
