#include "koopctl/fractional/fast_operator.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "checks.hpp"
#include "koopctl/fractional/exact_operator.hpp"

namespace koopctl::fractional {

FastOperator::FastOperator(double order, double h, int channels, Form form, double tolerance,
                           long max_samples)
    : h_(h), channels_(channels), form_(form) {
  internal::CheckStepAndChannels(h, channels);
  soe_ = CompressGlWeights(order, tolerance, max_samples, kWindow);
  subtract_initial_ = form == Form::kCaputo && order > 0.0;
  scale_ = std::pow(h, -order);
  GlWeights w(order);
  w.Extend(kWindow);
  window_weights_.assign(w.values().rbegin(), w.values().rend());
  ring_.assign(static_cast<std::size_t>(2 * kWindow) * channels_, 0.0);
  state_.assign(soe_->rho.size() * channels_, 0.0);
  initial_.assign(channels_, 0.0);
}

void FastOperator::Push(std::span<const double> f, std::span<double> out) {
  internal::CheckPush(f, out, channels_, n_);
  if (n_ == 0) std::copy(f.begin(), f.end(), initial_.begin());
  const Eigen::Index J = static_cast<Eigen::Index>(soe_->rho.size());
  const Eigen::Map<const Eigen::ArrayXd> sigma(soe_->sigma.data(), J);
  const Eigen::Map<const Eigen::ArrayXd> rho(soe_->rho.data(), J);
  const Eigen::Map<const Eigen::VectorXd> w(window_weights_.data(), kWindow);
  const long p = n_ % kWindow;
  for (int c = 0; c < channels_; ++c) {
    double* ring = ring_.data() + 2 * kWindow * c;
    // ring[p] holds g_{n-K0} (zero before K0 samples), which now leaves the window for the tail.
    const double leaving = ring[p];
    const double g = subtract_initial_ ? f[c] - initial_[c] : f[c];
    ring[p] = g;
    ring[p + kWindow] = g;  // mirror: ring[p+1 .. p+K0] is g_{n-K0+1}, ..., g_n, contiguous
    Eigen::Map<Eigen::ArrayXd> u(state_.data() + J * c, J);
    // U - sigma U rather than r U: sigma = 1 - r is exact where r ≈ 1 would have lost its digits,
    // and the steady state U = rho g / sigma is then reproduced to rounding.
    u += rho * leaving - sigma * u;
    const double window = w.dot(Eigen::Map<const Eigen::VectorXd>(ring + p + 1, kWindow));
    out[c] = scale_ * (window + u.sum());
  }
  ++n_;
}

void FastOperator::Reset() {
  n_ = 0;
  std::fill(ring_.begin(), ring_.end(), 0.0);
  std::fill(state_.begin(), state_.end(), 0.0);
}

std::unique_ptr<FractionalOperator> FastOperator::Clone() const {
  return std::make_unique<FastOperator>(*this);
}

}  // namespace koopctl::fractional
