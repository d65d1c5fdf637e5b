#pragma once
// Grünwald–Letnikov operator of near-constant cost per push (Method::kFast), full memory.
//
// The sum h^(-a) Σ_{k=0..n} w_k g_{n-k} (g = f, or f - f_0 for Caputo with a > 0) is split into
//  - a window k < K0 = kWindow, applied exactly from a ring buffer of the last K0 samples, and
//  - the tail k >= K0, where w_k ≈ ŵ_k = Σ_j rho_j r_j^(k-K0) (soe.hpp), so that
//        Σ_{k>=K0} ŵ_k g_{n-k} = Σ_j U_j(n),   U_j(n) = r_j U_j(n-1) + rho_j g_{n-K0}.
// Cost per push and channel: O(K0 + J); J grows like log N (measured at tolerance 1e-10: 60-72
// for N = 1e5, 96 for 1e7, <= 110 for 1e8). Memory O(K0 + J) per channel.
// The memory is never truncated: every past sample stays in the U_j.
//
// Error bound (for n < max_samples): with eps_w = weight_error_bound() <= tolerance,
//     |fast - exact| <= eps_w h^(-a) Σ_{k=K0..n} |w_k| |g_{n-k}|
//                    <= eps_w h^(-a) (Σ_k |w_k|) max|g|                                   (2)
// plus floating-point rounding (the U_j are updated as U - sigma U + rho g with sigma = 1 - r held
// exactly, so nodes with r ≈ 1 do not lose digits; see fast_operator.cpp).

#include <memory>
#include <span>
#include <vector>

#include "koopctl/fractional/operator.hpp"
#include "koopctl/fractional/soe.hpp"

namespace koopctl::fractional {

class FastOperator final : public FractionalOperator {
 public:
  static constexpr int kWindow = 32;
  /// Tail states are updated and summed in groups of kLanes (see Push).
  static constexpr int kLanes = 4;

  /// Throws InputError unless 0 < |order| < 1, h > 0, channels >= 1, and the weights can be
  /// compressed to `tolerance` over `max_samples`.
  FastOperator(double order, double h, int channels, Form form, double tolerance,
               long max_samples);

  void Push(std::span<const double> f, std::span<double> out) override;
  void Reset() override;
  std::unique_ptr<FractionalOperator> Clone() const override;

  double order() const override { return soe_->order; }
  double step() const override { return h_; }
  int channels() const override { return channels_; }
  Form form() const override { return form_; }
  long samples() const override { return n_; }

  /// Measured max relative error eps_w of the compressed weights (bound (2)).
  double weight_error_bound() const { return soe_->weight_error; }
  /// Number of exponentials J.
  int terms() const { return static_cast<int>(soe_->rho.size()); }
  const GlSoe& compression() const { return *soe_; }

 private:
  std::shared_ptr<const GlSoe> soe_;  // immutable model, shared by clones
  double h_;
  int channels_;
  Form form_;
  bool subtract_initial_;
  double scale_;  // h^(-a)
  std::vector<double> window_weights_;  // w_{K0-1}, ..., w_0 (reversed, see Push)
  long n_ = 0;
  // The compression's sigma and rho, zero-padded to a multiple of kLanes.
  std::vector<double> sigma_, rho_;
  // Data: per channel a mirrored ring of 2 K0 samples and the (padded) tail states.
  std::vector<double> ring_;
  std::vector<double> state_;
  std::vector<double> initial_;
};

}  // namespace koopctl::fractional
