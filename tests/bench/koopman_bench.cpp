// Identification at scale: 200,000 snapshot pairs of a 4-state, 2-input system lifted by
// monomials of degree 3 (34 functions) and 64 k-means thin-plate RBFs: 98 lifted functions,
// 100 regressors with the inputs. Closed form (LDLT of the normal equations) and Ceres (squared
// loss, one residual block per pair, one problem per output row).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "koopctl/koopman/koopman.hpp"

namespace {

using koopctl::MatrixX;
using koopctl::VectorX;
using namespace koopctl::koopman;

const Trajectories& Data() {
  static const Trajectories data = [] {
    Trajectories d;
    d.dt = 0.01;
    d.state_names = {"q1", "q2", "dq1", "dq2"};
    d.input_names = {"tau1", "tau2"};
    d.source = "bench";
    std::mt19937_64 rng(1);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int e = 0; e < 20; ++e) {  // 20 x 10,001 samples = 200,000 pairs
      MatrixX X(10001, 4), U(10001, 2);
      for (long i = 0; i < U.size(); ++i) U.data()[i] = normal(rng);
      for (int i = 0; i < 4; ++i) X(0, i) = normal(rng);
      for (long k = 0; k + 1 < X.rows(); ++k) {
        const double gain = 1.0 / (2.0 + std::cos(X(k, 1)));
        X(k + 1, 0) = X(k, 0) + 0.01 * X(k, 2);
        X(k + 1, 1) = X(k, 1) + 0.01 * X(k, 3);
        X(k + 1, 2) = 0.99 * X(k, 2) + 0.01 * (-9.81 * std::sin(X(k, 0)) + gain * U(k, 0));
        X(k + 1, 3) = 0.99 * X(k, 3) + 0.01 * (-9.81 * std::sin(X(k, 0) + X(k, 1)) + gain * U(k, 1));
      }
      d.states.push_back(X);
      d.inputs.push_back(U);
    }
    return d;
  }();
  return data;
}

IdentifyConfig Config(const std::string& solver) {
  return IdentifyConfig::FromJson(
      {{"method", "edmdc"},
       {"seed", 3},
       {"dictionary",
        {{{"type", "monomials"}, {"degree", 3}},
         {{"type", "rbf"}, {"kernel", "thin_plate"}, {"width", 2.0}, {"centers", {{"kmeans", 64}}}}}},
       {"regularization", {{"type", "ridge"}, {"lambda", 1e-8}}},
       {"solver", solver}},
      "bench.json");
}

void Identify200k(benchmark::State& state, const std::string& solver) {
  const Trajectories& data = Data();
  const IdentifyConfig config = Config(solver);
  for (auto _ : state) {
    const IdentifyResult result = Identify(data, config);
    benchmark::DoNotOptimize(result.model.A().data());
    state.counters["snapshots"] = static_cast<double>(result.snapshots);
    state.counters["regressors"] = result.regressors;
    state.counters["residual_rms"] = result.residual_rms;
    state.counters["condition_number"] = result.condition_number;
    const auto& summary = result.model.fit()["solver_summary"];
    if (summary.contains("iterations")) state.counters["ceres_iterations"] = summary["iterations"].get<double>();
    for (const auto& [phase, seconds] : result.timing.items()) state.counters[phase] = seconds.get<double>();
  }
}

void BM_IdentifyClosedForm(benchmark::State& state) { Identify200k(state, "closed_form"); }
void BM_IdentifyCeres(benchmark::State& state) { Identify200k(state, "ceres"); }
BENCHMARK(BM_IdentifyClosedForm)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_IdentifyCeres)->Unit(benchmark::kMillisecond)->Iterations(1);

// One KFOSMC-style call: the affine one-step map at a state (lift + products), per control period.
void BM_AffineStep(benchmark::State& state) {
  static const KoopmanModel model = Identify(Data(), Config("closed_form")).model;
  VectorX x = VectorX::Constant(4, 0.3), f0;
  MatrixX G;
  for (auto _ : state) {
    model.AffineStep(x, &f0, &G);
    benchmark::DoNotOptimize(f0.data());
  }
}
BENCHMARK(BM_AffineStep)->Unit(benchmark::kMicrosecond);

}  // namespace
