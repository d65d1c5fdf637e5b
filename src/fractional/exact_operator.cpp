#include "koopctl/fractional/exact_operator.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "checks.hpp"
#include "koopctl/core/error.hpp"

namespace koopctl::fractional {

void GlWeights::Extend(long n) {
  if (static_cast<long>(w_.size()) >= n) return;
  // Grow geometrically so that a push that needs one more weight is amortised O(1).
  w_.reserve(static_cast<std::size_t>(std::max<long>(n, 2 * static_cast<long>(w_.size()))));
  for (long k = static_cast<long>(w_.size()); k < n; ++k) {
    w_.push_back(w_.back() * (1.0 - (order_ + 1.0) / static_cast<double>(k)));
  }
}

ExactOperator::ExactOperator(double order, double h, int channels, Form form, long max_samples)
    : weights_(order), h_(h), channels_(channels), form_(form) {
  KOOPCTL_THROW_UNLESS(std::isfinite(order) && order > -1.0 && order < 2.0 && order != 0.0,
                       "fractional order: expected a value in (-1, 0) or (0, 2) for the exact "
                       "method, got "
                           << order);
  KOOPCTL_THROW_UNLESS(form != Form::kCaputo || order <= 1.0,
                       "fractional order: the Caputo form needs order <= 1 (for 1 < a < 2 it "
                       "would subtract t f'(0)); take D^(a-1) of the derivative, got "
                           << order);
  internal::CheckStepAndChannels(h, channels);
  KOOPCTL_THROW_UNLESS(max_samples >= 1,
                       "fractional max_samples: expected >= 1, got " << max_samples);
  subtract_initial_ = form == Form::kCaputo && order > 0.0;
  scale_ = std::pow(h, -order);
  capacity_ = std::min(max_samples, kInitialCapacity);
  history_.assign(static_cast<std::size_t>(capacity_) * channels_, 0.0);
  initial_.assign(channels_, 0.0);
  weights_.Extend(capacity_);
}

void ExactOperator::Grow() {
  // Doubling keeps each channel's block newest-first and flush with the block's end.
  const long new_capacity = 2 * capacity_;
  std::vector<double> grown(static_cast<std::size_t>(new_capacity) * channels_, 0.0);
  for (int c = 0; c < channels_; ++c) {
    const double* old_end = history_.data() + (c + 1) * capacity_;
    std::copy(old_end - n_, old_end, grown.data() + (c + 1) * new_capacity - n_);
  }
  history_.swap(grown);
  capacity_ = new_capacity;
  weights_.Extend(capacity_);
}

void ExactOperator::Push(std::span<const double> f, std::span<double> out) {
  internal::CheckPush(f, out, channels_, n_);
  if (n_ == 0) std::copy(f.begin(), f.end(), initial_.begin());
  if (n_ == capacity_) Grow();
  const long count = n_ + 1;
  const Eigen::Map<const Eigen::VectorXd> w(weights_.values().data(), count);
  for (int c = 0; c < channels_; ++c) {
    double* newest = history_.data() + (c + 1) * capacity_ - count;
    *newest = subtract_initial_ ? f[c] - initial_[c] : f[c];
    out[c] = scale_ * w.dot(Eigen::Map<const Eigen::VectorXd>(newest, count));
  }
  n_ = count;
}

void ExactOperator::Reset() {
  // Zeroing is not needed for correctness (only the n_ newest slots are read); n_ = 0 suffices.
  n_ = 0;
}

std::unique_ptr<FractionalOperator> ExactOperator::Clone() const {
  return std::make_unique<ExactOperator>(*this);
}

}  // namespace koopctl::fractional
