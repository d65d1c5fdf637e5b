#include "koopctl/sim/reference.hpp"

#include <algorithm>
#include <cmath>

#include "koopctl/core/error.hpp"

namespace koopctl::sim {

SineReference::SineReference(const Vec2& amplitude, const Vec2& omega, const Vec2& phase,
                             const Vec2& offset)
    : amplitude_(amplitude), omega_(omega), phase_(phase), offset_(offset) {}

ReferenceSample SineReference::Eval(double t) const {
  ReferenceSample r;
  for (int i = 0; i < 2; ++i) {
    const double arg = omega_[i] * t + phase_[i];
    const double s = std::sin(arg), c = std::cos(arg);
    r.q[i] = offset_[i] + amplitude_[i] * s;
    r.dq[i] = amplitude_[i] * omega_[i] * c;
    r.ddq[i] = -amplitude_[i] * omega_[i] * omega_[i] * s;
  }
  return r;
}

ReferenceSample ConstantReference::Eval(double) const {
  return {value_, Vec2::Zero(), Vec2::Zero()};
}

PiecewiseLinearReference::PiecewiseLinearReference(std::vector<double> times,
                                                   std::vector<Vec2> values)
    : times_(std::move(times)), values_(std::move(values)) {
  KOOPCTL_THROW_UNLESS(!times_.empty() && times_.size() == values_.size(),
                       "reference: expected at least one knot and as many values as times");
  for (size_t j = 1; j < times_.size(); ++j) {
    KOOPCTL_THROW_UNLESS(times_[j] > times_[j - 1], "reference: knot " << j << " at t = "
                                                        << times_[j]
                                                        << " does not come after t = "
                                                        << times_[j - 1]);
  }
}

ReferenceSample PiecewiseLinearReference::Eval(double t) const {
  if (t <= times_.front()) return {values_.front(), Vec2::Zero(), Vec2::Zero()};
  if (t >= times_.back()) return {values_.back(), Vec2::Zero(), Vec2::Zero()};
  const size_t j = std::upper_bound(times_.begin(), times_.end(), t) - times_.begin();  // t < t_j
  const double dt = times_[j] - times_[j - 1];
  const Vec2 slope = (values_[j] - values_[j - 1]) / dt;
  return {values_[j - 1] + slope * (t - times_[j - 1]), slope, Vec2::Zero()};
}

}  // namespace koopctl::sim
