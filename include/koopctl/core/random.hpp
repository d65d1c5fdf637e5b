#pragma once
// Seeded random draws that give the same numbers with every standard library: mt19937_64 is
// specified bit-exactly by the standard, and the values are made from its raw output (the
// std:: distributions' algorithms are implementation-defined).

#include <climits>
#include <cstdint>
#include <random>

namespace koopctl {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform on [0, 1), 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  std::uint64_t Bits() { return engine_(); }
  /// Uniform on {0, ..., n - 1} (n >= 1): raw draws above the largest multiple of n are redrawn,
  /// so that no value is favoured (the std:: integer distributions do this their own way).
  std::uint64_t Below(std::uint64_t n) {
    const std::uint64_t reject_from = n * (UINT64_MAX / n);  // a multiple of n
    std::uint64_t bits = engine_();
    while (bits >= reject_from) bits = engine_();
    return bits % n;
  }

 private:
  std::mt19937_64 engine_;
};

/// A well-mixed seed for stream `index` of a run seeded with `seed` (SplitMix64 finaliser), so
/// that episode k's draws do not depend on how many draws episode k-1 made. This is the one way
/// koopctl derives a seed from another: every sub-stream (episodes, searches, dictionary items,
/// subsamples) goes through it.
inline std::uint64_t SubSeed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace koopctl
