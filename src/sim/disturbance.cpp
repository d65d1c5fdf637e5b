#include "koopctl/sim/disturbance.hpp"

#include <cmath>

#include "koopctl/core/error.hpp"

namespace koopctl::sim {

Vec2 SineDisturbance::Eval(double t) const {
  return {amplitude_[0] * std::sin(omega_[0] * t + phase_[0]),
          amplitude_[1] * std::sin(omega_[1] * t + phase_[1])};
}

BandLimitedNoise::BandLimitedNoise(const Vec2& stddev, double bandwidth, int components,
                                   std::uint64_t seed)
    : signal_(stddev, bandwidth, components, seed, "disturbance") {}

}  // namespace koopctl::sim
