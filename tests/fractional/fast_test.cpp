// Fast (sum-of-exponentials) operator against the full-memory GL sum, and the contract every
// operator keeps: Reset() repeats a run bit for bit, Clone() continues identically.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "koopctl/fractional/exact_operator.hpp"
#include "koopctl/fractional/fast_operator.hpp"

namespace koopctl::fractional {
namespace {

constexpr unsigned kSeed = 20240611;  // fixed seed of the random channel
constexpr double kH = 1e-3;

// Three channels: a power law, a shifted sine and seeded uniform noise in [-1, 1].
std::vector<std::vector<double>> Signals(long n) {
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  std::vector<std::vector<double>> f(n, std::vector<double>(3));
  for (long k = 0; k < n; ++k) {
    const double t = kH * static_cast<double>(k);
    f[k] = {std::pow(t, 1.5), 0.5 + std::sin(3.0 * t), noise(rng)};
  }
  return f;
}

struct Agreement {
  double worst_bound_ratio = 0.0;  // max |fast - exact| / bound (2) of fast_operator.hpp
  double worst_smooth_rel = 0.0;   // max |fast - exact| / |exact| on the smooth channels
};

// Pushes n samples through `fast`, and at checkpoints compares with the GL sum taken directly
// over the whole history with the recurrence weights (what ExactOperator computes, without its
// O(n^2) cost over a 1e5-sample run).
Agreement Compare(FastOperator& fast, const std::vector<std::vector<double>>& f, Form form) {
  const double a = fast.order();
  const long n = static_cast<long>(f.size());
  GlWeights weights(a);
  weights.Extend(n);
  const auto& w = weights.values();
  const double scale = std::pow(kH, -a);
  const bool caputo = form == Form::kCaputo && a > 0;
  const std::vector<long> checkpoints = {0, 31, 32, 33, 100, 1000, 9999, 54321, n - 1};
  Agreement result;
  std::vector<double> out(3);
  std::size_t next = 0;
  for (long m = 0; m < n; ++m) {
    fast.Push(f[m], out);
    if (next == checkpoints.size() || m != checkpoints[next]) continue;
    ++next;
    for (int c = 0; c < 3; ++c) {
      double exact = 0.0, tail_abs = 0.0, all_abs = 0.0;
      for (long k = 0; k <= m; ++k) {
        const double g = caputo ? f[m - k][c] - f[0][c] : f[m - k][c];
        exact += w[k] * g;
        all_abs += std::abs(w[k] * g);
        if (k >= FastOperator::kWindow) tail_abs += std::abs(w[k] * g);
      }
      exact *= scale;
      // Bound (2) plus rounding: J ~ 100 states and sums over 1e5 terms, each with a relative
      // rounding of ~1e-16, give ~1e-13 of the absolute sum; 1e-12 leaves a margin of 10.
      // (1e-300 keeps the bound positive where g is identically 0, e.g. Caputo at m = 0.)
      const double bound =
          scale * (fast.weight_error_bound() * tail_abs + 1e-12 * all_abs) + 1e-300;
      const double diff = std::abs(out[c] - exact);
      result.worst_bound_ratio = std::max(result.worst_bound_ratio, diff / bound);
      if (c < 2 && m > 0 && exact != 0.0) {
        result.worst_smooth_rel = std::max(result.worst_smooth_rel, diff / std::abs(exact));
      }
    }
  }
  return result;
}

TEST(fractional_fast, AgreesWithExactWithinTheStatedBound) {
  const long n = 100'000;
  const auto f = Signals(n);
  for (double a : {-0.75, -0.25, 0.25, 0.5, 0.75}) {
    for (Form form : {Form::kRiemannLiouville, Form::kCaputo}) {
      FastOperator fast(a, kH, 3, form, 1e-10, n);
      EXPECT_LE(fast.weight_error_bound(), 1e-10);
      const Agreement agreement = Compare(fast, f, form);
      EXPECT_LE(agreement.worst_bound_ratio, 1.0) << "a=" << a << " " << ToString(form);
      // Smooth signals: the weight error (<= 1e-10) averages over many weights; 1e-9 is the
      // target of the fast method.
      EXPECT_LE(agreement.worst_smooth_rel, 1e-9) << "a=" << a << " " << ToString(form);
      std::printf("a=%5.2f %-17s J=%3d eps_w=%.2e worst/bound=%.2e smooth rel=%.2e\n", a,
                  ToString(form).c_str(), fast.terms(), fast.weight_error_bound(),
                  agreement.worst_bound_ratio, agreement.worst_smooth_rel);
    }
  }
}

TEST(fractional_fast, MatchesExactOperatorOnEveryPush) {
  const long n = 20'000;
  const auto f = Signals(n);
  for (double a : {-0.5, 0.5}) {
    FastOperator fast(a, kH, 3, Form::kCaputo, 1e-10, n);
    auto exact = MakeOperator(a, kH, 3, Form::kCaputo, {Method::kExact, 1e-10, n});
    std::vector<double> of(3), oe(3);
    double abs_weights = 0.0, worst_ratio = 0.0, worst_power_rel = 0.0;
    std::vector<double> max_g(3, 0.0);
    GlWeights w(a);
    w.Extend(n);
    for (long m = 0; m < n; ++m) {
      fast.Push(f[m], of);
      exact->Push(f[m], oe);
      abs_weights += std::abs(w.values()[m]);
      for (int c = 0; c < 3; ++c) {
        const double g = a > 0 ? f[m][c] - f[0][c] : f[m][c];
        max_g[c] = std::max(max_g[c], std::abs(g));
        // Second form of bound (2); 1e-12 of the same scale covers rounding (see above).
        const double bound = (fast.weight_error_bound() + 1e-12) * std::pow(kH, -a) *
                             abs_weights * (max_g[c] + 1e-300);
        worst_ratio = std::max(worst_ratio, std::abs(of[c] - oe[c]) / bound);
      }
      // t^1.5 has a strictly positive derivative and integral for m > 0.
      if (m > 0) worst_power_rel = std::max(worst_power_rel, std::abs(of[0] / oe[0] - 1.0));
    }
    EXPECT_LE(worst_ratio, 1.0) << "a=" << a;
    // Same 1e-9 target as above.
    EXPECT_LE(worst_power_rel, 1e-9) << "a=" << a;
  }
}

// The contract shared by both methods.
void ExpectResetAndCloneRepeat(Method method) {
  const auto f = Signals(3000);
  auto op = MakeOperator(0.75, kH, 3, Form::kCaputo, {method, 1e-10, 10'000});
  auto run = [&](FractionalOperator& o, long from, long to) {
    std::vector<double> outs, out(3);
    for (long m = from; m < to; ++m) {
      o.Push(f[m], out);
      outs.insert(outs.end(), out.begin(), out.end());
    }
    return outs;
  };
  const auto first = run(*op, 0, 3000);
  op->Reset();
  EXPECT_EQ(op->samples(), 0);
  EXPECT_EQ(run(*op, 0, 3000), first);  // bit for bit
  op->Reset();
  run(*op, 0, 1500);
  auto clone = op->Clone();
  EXPECT_EQ(clone->samples(), 1500);
  EXPECT_EQ(run(*clone, 1500, 3000), run(*op, 1500, 3000));
}

// Suite names start with "fractional" so that `ctest -R fractional` selects them.
TEST(fractional_fast, ResetAndCloneRepeatBitForBit) {
  ExpectResetAndCloneRepeat(Method::kFast);
}
TEST(fractional_exact, ResetAndCloneRepeatBitForBit) {
  ExpectResetAndCloneRepeat(Method::kExact);
}

TEST(fractional_fast, CompressionIsMeasuredOverTheHistoryLength) {
  const auto soe = CompressGlWeights(-0.75, 1e-10, 1'000'000, FastOperator::kWindow);
  EXPECT_LE(soe->weight_error, 1e-10);
  EXPECT_GE(soe->checked_up_to, 990'000);  // the geometric sample reaches the last k
  // A looser tolerance needs fewer nodes.
  EXPECT_LT(CompressGlWeights(-0.75, 1e-6, 1'000'000, FastOperator::kWindow)->rho.size(),
            soe->rho.size());
}

}  // namespace
}  // namespace koopctl::fractional
