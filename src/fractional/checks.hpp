#pragma once
// Argument checks shared by the fractional operators (private to src/fractional).

#include <cmath>
#include <cstddef>
#include <span>

#include "koopctl/core/error.hpp"
#include "koopctl/fractional/operator.hpp"

namespace koopctl::fractional::internal {

inline void CheckStepAndChannels(double h, int channels) {
  KOOPCTL_THROW_UNLESS(std::isfinite(h) && h > 0,
                       "fractional h: expected a finite step > 0, got " << h);
  KOOPCTL_THROW_UNLESS(channels >= 1, "fractional channels: expected >= 1, got " << channels);
}

/// Throws the InputError that CheckPush found (kept out of line: pushes are the inner loop).
[[gnu::cold, gnu::noinline]] inline void ThrowBadPush(std::span<const double> f,
                                                      std::span<double> out, int channels,
                                                      long n) {
  KOOPCTL_THROW_UNLESS(f.size() == static_cast<std::size_t>(channels),
                       "fractional Push f: expected size " << channels << ", got " << f.size());
  KOOPCTL_THROW_UNLESS(out.size() == static_cast<std::size_t>(channels),
                       "fractional Push out: expected size " << channels << ", got "
                                                             << out.size());
  for (std::size_t c = 0; c < f.size(); ++c) {
    KOOPCTL_THROW_UNLESS(std::isfinite(f[c]), "fractional Push f[" << c << "] at sample " << n
                                                                   << ": expected a finite "
                                                                      "value, got "
                                                                   << f[c]);
  }
}

/// Sizes must match, and a non-finite sample is refused: it would poison the whole memory.
inline void CheckPush(std::span<const double> f, std::span<double> out, int channels, long n) {
  bool ok = f.size() == static_cast<std::size_t>(channels) && out.size() == f.size();
  for (std::size_t c = 0; ok && c < f.size(); ++c) ok = std::isfinite(f[c]);
  if (!ok) [[unlikely]] ThrowBadPush(f, out, channels, n);
}

}  // namespace koopctl::fractional::internal
