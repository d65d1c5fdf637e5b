// Cost of one Push (2 channels) against the length of the history already held.
// The history is pre-filled outside the timing; each timed iteration is one push at that length.
// Each push lengthens the history by one, so the exact operator runs a fixed 100 iterations
// (<= 10% growth at 1e3); kFast is sized for 1e7 samples at every length, so J is the same and
// only the history length varies.

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "koopctl/fractional/fast_operator.hpp"

namespace {

using koopctl::fractional::Form;
using koopctl::fractional::MakeOperator;
using koopctl::fractional::Method;

void PushAtLength(benchmark::State& state, Method method) {
  const long length = state.range(0);
  const long max_samples = 10'000'000;  // > pre-fill + timed pushes at every length
  auto op = MakeOperator(0.75, 1e-4, 2, Form::kCaputo, {method, 1e-10, max_samples});
  std::vector<double> f(2), out(2);
  long k = 0;
  auto sample = [&] {
    const double t = 1e-4 * static_cast<double>(k++);
    f[0] = std::sin(t);
    f[1] = std::cos(3.0 * t);
  };
  for (long i = 0; i < length; ++i) {
    sample();
    op->Push(f, out);
  }
  for (auto _ : state) {
    sample();
    op->Push(f, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["history"] = static_cast<double>(length);
  if (const auto* fast = dynamic_cast<const koopctl::fractional::FastOperator*>(op.get())) {
    state.counters["terms"] = fast->terms();
  }
}

void BM_FastPush(benchmark::State& state) { PushAtLength(state, Method::kFast); }
void BM_ExactPush(benchmark::State& state) { PushAtLength(state, Method::kExact); }

BENCHMARK(BM_FastPush)->Arg(1'000)->Arg(10'000)->Arg(100'000)->Arg(1'000'000);
BENCHMARK(BM_ExactPush)->Arg(1'000)->Arg(10'000)->Arg(100'000)->Iterations(100);

}  // namespace
