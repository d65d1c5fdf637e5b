#include "koopctl/fractional/fast_operator.hpp"

#include <algorithm>
#include <cmath>

#include "checks.hpp"
#include "koopctl/fractional/exact_operator.hpp"

namespace koopctl::fractional {
namespace {

constexpr int kLanes = FastOperator::kLanes;
static_assert(kLanes == 4 && FastOperator::kWindow % kLanes == 0, "PushChannel sums 4 lanes");

// Function multiversioning is an x86 ifunc feature; elsewhere the one portable version is built.
#if defined(__x86_64__) && defined(__GNUC__)
#define KOOPCTL_PUSH_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define KOOPCTL_PUSH_CLONES
#endif
// No FMA contraction: GCC takes it as a function attribute, clang as a pragma in the body.
#if defined(__GNUC__) && !defined(__clang__)
#define KOOPCTL_NO_CONTRACT __attribute__((optimize("fp-contract=off")))
#else
#define KOOPCTL_NO_CONTRACT
#endif

// Σ_j U_j after U_j += rho_j leaving - sigma_j U_j, and Σ_k w_k x_k over the window, for one
// channel: the whole cost of a push. U - sigma U rather than r U: sigma = 1 - r is exact where
// r ≈ 1 would have lost its digits, and the steady state U = rho g / sigma is then reproduced to
// rounding. kLanes partial sums keep the adds independent (one running sum would wait on each
// add's latency) and fix the summation order. Cloned for AVX2 (4 doubles per instruction) with a
// portable fallback picked at load time; neither clone may contract to FMA, so both do the same
// IEEE operations in the same order and give the same bits.
KOOPCTL_PUSH_CLONES KOOPCTL_NO_CONTRACT double PushChannel(
    double* u, const double* sigma, const double* rho, std::size_t J, double leaving,
    const double* w, const double* x) {
#if defined(__clang__)
#pragma clang fp contract(off)
#endif
  double tail[kLanes] = {};
  for (std::size_t j = 0; j < J; j += kLanes) {
    for (int l = 0; l < kLanes; ++l) {
      const double v = u[j + l] + (rho[j + l] * leaving - sigma[j + l] * u[j + l]);
      u[j + l] = v;
      tail[l] += v;
    }
  }
  double window[kLanes] = {};
  for (int k = 0; k < FastOperator::kWindow; k += kLanes) {
    for (int l = 0; l < kLanes; ++l) window[l] += w[k + l] * x[k + l];
  }
  return ((window[0] + window[1]) + (window[2] + window[3])) +
         ((tail[0] + tail[1]) + (tail[2] + tail[3]));
}

}  // namespace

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
  // Padded to a multiple of kLanes with sigma = rho = 0: such a state stays 0 and adds nothing,
  // and the push loop needs no remainder.
  const std::size_t J = soe_->rho.size();
  const std::size_t padded = (J + kLanes - 1) / kLanes * kLanes;
  sigma_.assign(padded, 0.0);
  rho_.assign(padded, 0.0);
  std::copy(soe_->sigma.begin(), soe_->sigma.end(), sigma_.begin());
  std::copy(soe_->rho.begin(), soe_->rho.end(), rho_.begin());
  state_.assign(padded * channels_, 0.0);
  initial_.assign(channels_, 0.0);
}

void FastOperator::Push(std::span<const double> f, std::span<double> out) {
  internal::CheckPush(f, out, channels_, n_);
  if (n_ == 0) std::copy(f.begin(), f.end(), initial_.begin());
  const std::size_t J = sigma_.size();
  const long p = n_ % kWindow;
  for (int c = 0; c < channels_; ++c) {
    double* ring = ring_.data() + 2 * kWindow * c;
    // ring[p] holds g_{n-K0} (zero before K0 samples), which now leaves the window for the tail.
    const double leaving = ring[p];
    const double g = subtract_initial_ ? f[c] - initial_[c] : f[c];
    ring[p] = g;
    ring[p + kWindow] = g;  // mirror: ring[p+1 .. p+K0] is g_{n-K0+1}, ..., g_n, contiguous
    out[c] = scale_ * PushChannel(state_.data() + J * c, sigma_.data(), rho_.data(), J, leaving,
                                  window_weights_.data(), ring + p + 1);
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
