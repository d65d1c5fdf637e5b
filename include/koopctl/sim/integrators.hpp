#pragma once
// ODE integrators for ẋ = f(t, x) on fixed-size Eigen vectors (no allocation per step).
//
//  - Rk4Step: the classical fourth-order Runge–Kutta step.
//  - IntegrateDormandPrince: adaptive Dormand–Prince 5(4) with FSAL and the standard
//    error-per-step control (Hairer, Nørsett & Wanner, Solving ODEs I, II.4), the method behind
//    MATLAB's ode45. The error of each step is measured against atol + rtol·max(|x|, |x_new|).

#include <algorithm>
#include <cmath>

namespace koopctl::sim {

template <class Vec, class F>
Vec Rk4Step(F&& f, double t, const Vec& x, double h) {
  const Vec k1 = f(t, x);
  const Vec k2 = f(t + 0.5 * h, (x + 0.5 * h * k1).eval());
  const Vec k3 = f(t + 0.5 * h, (x + 0.5 * h * k2).eval());
  const Vec k4 = f(t + h, (x + h * k3).eval());
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

struct DormandPrinceOptions {
  double rtol = 1e-8;
  double atol = 1e-10;
  double min_step = 1e-12;  ///< a step below this means the solution blew up
  long max_steps = 10'000'000;
};

/// Working state carried across calls so that consecutive intervals reuse the step size.
struct DormandPrinceState {
  double h = 0;  ///< next trial step; 0 picks one from the interval length
  long steps = 0, rejected = 0;
};

/// Integrates x from t0 to t1 in place. Returns false if the step size collapsed below min_step or
/// the step budget ran out (the caller reports that as divergence).
template <class Vec, class F>
bool IntegrateDormandPrince(F&& f, double t0, double t1, Vec& x, DormandPrinceState& state,
                            const DormandPrinceOptions& options) {
  // Dormand–Prince 5(4) tableau.
  constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  constexpr double a21 = 1.0 / 5;
  constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                   a54 = -212.0 / 729;
  constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                   a64 = 49.0 / 176, a65 = -5103.0 / 18656;
  constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                   b6 = 11.0 / 84;
  // Error coefficients b - b̂ (b̂ the embedded fourth-order weights).
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                   e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;

  double t = t0;
  double h = state.h > 0 ? state.h : (t1 - t0);
  Vec k1 = f(t, x);
  while (t < t1) {
    if (state.steps >= options.max_steps) return false;
    const bool last = t + h >= t1;
    const double step = last ? t1 - t : h;
    const Vec k2 = f(t + c2 * step, (x + step * a21 * k1).eval());
    const Vec k3 = f(t + c3 * step, (x + step * (a31 * k1 + a32 * k2)).eval());
    const Vec k4 = f(t + c4 * step, (x + step * (a41 * k1 + a42 * k2 + a43 * k3)).eval());
    const Vec k5 =
        f(t + c5 * step, (x + step * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4)).eval());
    const Vec k6 = f(t + step,
                     (x + step * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5)).eval());
    const Vec x_new = x + step * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
    const Vec k7 = f(t + step, x_new);
    const Vec err = step * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
    double norm = 0;
    for (int i = 0; i < x.size(); ++i) {
      const double scale = options.atol + options.rtol * std::max(std::abs(x[i]), std::abs(x_new[i]));
      norm += (err[i] / scale) * (err[i] / scale);
    }
    norm = std::sqrt(norm / static_cast<double>(x.size()));
    ++state.steps;
    if (!std::isfinite(norm)) return false;
    // Step-size update with safety factor 0.9 and growth bounded to [0.2, 5].
    const double factor = norm == 0 ? 5.0 : std::clamp(0.9 * std::pow(norm, -0.2), 0.2, 5.0);
    if (norm <= 1.0) {
      t = last ? t1 : t + step;
      x = x_new;
      k1 = k7;  // first-same-as-last
      if (!last || step == h) h = step * factor;
    } else {
      ++state.rejected;
      h = step * std::min(1.0, factor);
      if (h < options.min_step) return false;
    }
  }
  state.h = h;
  return true;
}

}  // namespace koopctl::sim
