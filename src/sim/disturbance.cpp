#include "koopctl/sim/disturbance.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include "koopctl/core/error.hpp"

namespace koopctl::sim {

Vec2 SineDisturbance::Eval(double t) const {
  return {amplitude_[0] * std::sin(omega_[0] * t + phase_[0]),
          amplitude_[1] * std::sin(omega_[1] * t + phase_[1])};
}

BandLimitedNoise::BandLimitedNoise(const Vec2& stddev, double bandwidth, int components,
                                   std::uint64_t seed) {
  KOOPCTL_THROW_UNLESS(bandwidth > 0 && std::isfinite(bandwidth),
                       "disturbance.bandwidth: expected a value > 0 [rad/s], got " << bandwidth);
  KOOPCTL_THROW_UNLESS(components >= 1,
                       "disturbance.components: expected at least 1, got " << components);
  KOOPCTL_THROW_UNLESS((stddev.array() >= 0).all(),
                       "disturbance.stddev: expected values >= 0, got " << stddev.transpose());
  // mt19937_64 is specified bit-exactly by the standard; the phases are drawn from its raw output
  // (not a std:: distribution, whose algorithm is implementation-defined) so that a seed gives
  // the same signal with every standard library.
  std::mt19937_64 rng(seed);
  const auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  for (int j = 1; j <= components; ++j) {
    omega_.push_back(bandwidth * j / components);
    phase_.push_back(Vec2(2 * std::numbers::pi * uniform(), 2 * std::numbers::pi * uniform()));
  }
  // A sum of n unit cosines with distinct frequencies has mean square n / 2 over time.
  amplitude_ = stddev * std::sqrt(2.0 / components);
}

Vec2 BandLimitedNoise::Eval(double t) const {
  Vec2 d = Vec2::Zero();
  for (size_t j = 0; j < omega_.size(); ++j) {
    d[0] += std::cos(omega_[j] * t + phase_[j][0]);
    d[1] += std::cos(omega_[j] * t + phase_[j][1]);
  }
  return amplitude_.cwiseProduct(d);
}

}  // namespace koopctl::sim
