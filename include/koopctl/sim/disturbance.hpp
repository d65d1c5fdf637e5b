#pragma once
// Torque disturbances d(t) added to the joint torques, functions of continuous time so that
// adaptive integrators see them exactly.
//  - none, constant, sine (amplitude, ω [rad/s], phase), step (value from time t_s on).
//  - BandLimitedNoise: a seeded random multisine (core/multisine.hpp) whose standard deviation
//    over time is `stddev` per joint. Same seed, same signal.

#include <cstdint>
#include <memory>
#include <vector>

#include "koopctl/core/multisine.hpp"
#include "koopctl/core/types.hpp"

namespace koopctl::sim {

class Disturbance {
 public:
  virtual ~Disturbance() = default;
  virtual Vec2 Eval(double t) const = 0;
};

class NoDisturbance final : public Disturbance {
 public:
  Vec2 Eval(double) const override { return Vec2::Zero(); }
};

class ConstantDisturbance final : public Disturbance {
 public:
  explicit ConstantDisturbance(const Vec2& value) : value_(value) {}
  Vec2 Eval(double) const override { return value_; }

 private:
  Vec2 value_;
};

class SineDisturbance final : public Disturbance {
 public:
  SineDisturbance(const Vec2& amplitude, const Vec2& omega, const Vec2& phase)
      : amplitude_(amplitude), omega_(omega), phase_(phase) {}
  Vec2 Eval(double t) const override;

 private:
  Vec2 amplitude_, omega_, phase_;
};

class StepDisturbance final : public Disturbance {
 public:
  StepDisturbance(double time, const Vec2& value) : time_(time), value_(value) {}
  Vec2 Eval(double t) const override { return t >= time_ ? value_ : Vec2::Zero(); }

 private:
  double time_;
  Vec2 value_;
};

class BandLimitedNoise final : public Disturbance {
 public:
  /// bandwidth [rad/s] > 0, components >= 1, stddev >= 0 per joint.
  BandLimitedNoise(const Vec2& stddev, double bandwidth, int components, std::uint64_t seed);
  Vec2 Eval(double t) const override { return signal_.Eval(t); }

 private:
  SeededMultisine signal_;
};

}  // namespace koopctl::sim
