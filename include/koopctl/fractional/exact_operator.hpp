#pragma once
// Full-memory Grünwald–Letnikov operator (Method::kExact).
//
//     D^a f(t_n) ≈ h^(-a) Σ_{k=0..n} w_k g_{n-k},   w_0 = 1,  w_k = w_{k-1} (1 - (a + 1) / k),
//
// with g = f (Riemann–Liouville) or g = f - f_0 (Caputo, a > 0; for a < 0 Caputo means RL).
// Cost O(n) per push and O(n) memory per channel: the reference that kFast is checked against.
//
// Layout: each channel keeps its history newest-first in one contiguous block that grows towards
// lower addresses (g_n, g_{n-1}, ..., g_0), so the sum is a forward dot product with w_0..w_n that
// Eigen vectorises; the weights are grown by the recurrence once and shared by all channels.
// Storage doubles when full (amortised O(1), no allocation on most pushes); the first block holds
// min(max_samples, kInitialCapacity) samples.

#include <span>
#include <vector>

#include "koopctl/fractional/operator.hpp"

namespace koopctl::fractional {

/// Grows the GL weights w_0..w_{n-1} of order a by the recurrence (never by gamma binomials).
class GlWeights {
 public:
  explicit GlWeights(double order) : order_(order), w_{1.0} {}
  /// Makes sure w_0..w_{n-1} exist.
  void Extend(long n);
  const std::vector<double>& values() const { return w_; }
  double order() const { return order_; }

 private:
  double order_;
  std::vector<double> w_;
};

class ExactOperator final : public FractionalOperator {
 public:
  static constexpr long kInitialCapacity = 1L << 16;

  /// Throws InputError unless order is in (-1, 0) ∪ (0, 2) (<= 1 for Caputo), h > 0 and finite,
  /// channels >= 1.
  ExactOperator(double order, double h, int channels, Form form, long max_samples);

  void Push(std::span<const double> f, std::span<double> out) override;
  void Reset() override;
  std::unique_ptr<FractionalOperator> Clone() const override;

  double order() const override { return weights_.order(); }
  double step() const override { return h_; }
  int channels() const override { return channels_; }
  Form form() const override { return form_; }
  long samples() const override { return n_; }

 private:
  void Grow();

  GlWeights weights_;
  double h_;
  int channels_;
  Form form_;
  bool subtract_initial_;  // Caputo with a > 0: the sum acts on f - f_0.
  double scale_;           // h^(-a)
  long capacity_;          // samples per channel that history_ can hold
  long n_ = 0;
  std::vector<double> history_;  // channel c occupies [c * capacity_, (c + 1) * capacity_)
  std::vector<double> initial_;  // f_0 per channel
};

}  // namespace koopctl::fractional
