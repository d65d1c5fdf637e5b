// Identification at scale: 200,000 snapshot pairs of a 4-state, 2-input system lifted by
// monomials of degree 3 (34 functions) and 64 k-means thin-plate RBFs: 98 lifted functions,
// 100 regressors with the inputs. Closed form (LDLT of the normal equations) and Ceres (squared
// loss, one residual block per pair, one problem per output row).
#include <benchmark/benchmark.h>

#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <random>

#include <Eigen/Core>

#include "koopctl/koopman/koopman.hpp"

namespace {

using koopctl::MatrixX;
using koopctl::VectorX;
using namespace koopctl::koopman;

Trajectories MakeData(int episodes, std::uint64_t seed) {
  Trajectories d;
  d.dt = 0.01;
  d.state_names = {"q1", "q2", "dq1", "dq2"};
  d.input_names = {"tau1", "tau2"};
  d.source = "bench";
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int e = 0; e < episodes; ++e) {  // 10,000 pairs each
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
}

const Trajectories& Data() {
  static const Trajectories data = MakeData(20, 1);  // 200,000 pairs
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

// Issue 19: the fit at 400k snapshot pairs against the Gram floor. mono3 is monomials to degree 3
// (35 functions, 37 regressors); the recommended lift is problems/arm_identify.json's (153).
// held_out_nrmse is the mean one-step nrmse on 40,000 other pairs, to compare the solves.
const Trajectories& Data400k() {
  static const Trajectories data = MakeData(40, 2);
  return data;
}
const Trajectories& HeldOut() {
  static const Trajectories data = MakeData(4, 3);
  return data;
}

nlohmann::json Lift(const std::string& name) {
  if (name == "mono3") return {{{"type", "monomials"}, {"degree", 3}}};
  return {{{"type", "identity"}},
          {{"type", "trig"}, {"of", {"q1", "q2"}}, {"sums", "pairs"}},
          {{"type", "hermite"}, {"degree", 4}},
          {{"type", "input_product"}, {"dictionary", {{{"type", "trig"}, {"of", {"q2"}}}, {{"type", "hermite"}, {"degree", 3}}}}}};
}

void Identify400k(benchmark::State& state, const std::string& lift, const std::string& factorization) {
  const IdentifyConfig config = IdentifyConfig::FromJson(
      {{"method", "edmdc"},
       {"dictionary", Lift(lift)},
       {"regularization", {{"type", "ridge"}, {"lambda", 3e-11}}},
       {"closed_form", {{"factorization", factorization}}}},
      "bench.json");
  for (auto _ : state) {
    const IdentifyResult result = Identify(Data400k(), config);
    benchmark::DoNotOptimize(result.model.A().data());
    state.counters["snapshots"] = static_cast<double>(result.snapshots);
    state.counters["regressors"] = result.regressors;
    state.counters["effective_rank"] = result.effective_rank;
    state.counters["cond_regularized"] = result.condition_regularized;
    for (const auto& [phase, seconds] : result.timing.items()) state.counters[phase] = seconds.get<double>();
    state.PauseTiming();
    state.counters["held_out_nrmse"] = Validate(result.model, HeldOut(), 1).nrmse.mean();
    state.ResumeTiming();
  }
}
BENCHMARK_CAPTURE(Identify400k, mono3_auto, "mono3", "auto")->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(Identify400k, recommended_auto, "recommended", "auto")->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(Identify400k, recommended_ldlt, "recommended", "ldlt")->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(Identify400k, recommended_cod, "recommended", "cod")->Unit(benchmark::kMillisecond)->Iterations(1);

// The floor: one Gram of N x r stacked regressors, as BLAS dsyrk (the lower triangle, N r² / 2
// multiply-adds) and as Eigen's plain product (N r²). N = 100,000: the time scales with N.
void GramFloor(benchmark::State& state, bool triangle) {
  const long n = 100000, r = state.range(0);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> normal(0.0, 1.0);
  MatrixX theta(r, n);  // column k is θ_k, as identify's chunks hold it
  for (long i = 0; i < theta.size(); ++i) theta.data()[i] = normal(rng);
  MatrixX gram(r, r);
  for (auto _ : state) {
    gram.setZero();
    if (triangle) gram.selfadjointView<Eigen::Lower>().rankUpdate(theta);
    else gram.noalias() = theta * theta.transpose();
    benchmark::DoNotOptimize(gram.data());
  }
  state.counters["multiply_adds_per_s"] = benchmark::Counter(
      static_cast<double>(n) * r * r * (triangle ? 0.5 : 1.0), benchmark::Counter::kIsIterationInvariantRate);
}
void BM_GramSyrk(benchmark::State& state) { GramFloor(state, true); }
void BM_GramProduct(benchmark::State& state) { GramFloor(state, false); }
BENCHMARK(BM_GramSyrk)->Arg(37)->Arg(153)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GramProduct)->Arg(37)->Arg(153)->Unit(benchmark::kMillisecond);

// Issue 18, must-show 4: Huber by IRLS (one weight per snapshot, from the closed form) against the
// closed form on the same 200k x 100 data, paired in one run on 2 threads (oneTBB). 5 % of the
// snapshots' targets carry outliers (+10; the clean fit's residual rms is 0.026 per state, so the
// scale 0.2 keeps clean pairs inside the quadratic part). Times are process CPU (std::clock: the
// machine is shared) and wall; the ratio is Huber's CPU over the closed form's.
double CpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

const Trajectories& DataWithOutliers() {
  static const Trajectories data = [] {
    Trajectories d = MakeData(20, 1);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (auto& X : d.states)
      for (long k = 1; k < X.rows(); ++k)
        if (u(rng) < 0.05) X.row(k).array() += 10.0;  // a spike in one sample: that pair's target
    return d;
  }();
  return data;
}

void BM_HuberIrlsOverClosedForm(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  const IdentifyConfig closed = Config("closed_form");
  nlohmann::json huber_json = {{"method", "edmdc"}, {"seed", 3},
                               {"dictionary", {{{"type", "monomials"}, {"degree", 3}},
                                               {{"type", "rbf"}, {"kernel", "thin_plate"}, {"width", 2.0},
                                                {"centers", {{"kmeans", 64}}}}}},
                               {"regularization", {{"type", "ridge"}, {"lambda", 1e-8}}},
                               {"solver", "ceres"}, {"loss", {{"type", "huber"}, {"scale", 0.2}}}};
  const IdentifyConfig huber = IdentifyConfig::FromJson(huber_json, "bench.json");
  for (auto _ : state) {
    double c0 = CpuSeconds();
    auto w0 = std::chrono::steady_clock::now();
    const IdentifyResult a = Identify(DataWithOutliers(), closed);
    const double closed_cpu = CpuSeconds() - c0;
    const double closed_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    c0 = CpuSeconds();
    w0 = std::chrono::steady_clock::now();
    const IdentifyResult b = Identify(DataWithOutliers(), huber);
    const double huber_cpu = CpuSeconds() - c0;
    const double huber_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    benchmark::DoNotOptimize(a.model.A().data());
    benchmark::DoNotOptimize(b.model.A().data());
    state.counters["closed_form_cpu_s"] = closed_cpu;
    state.counters["closed_form_wall_s"] = closed_wall;
    state.counters["huber_cpu_s"] = huber_cpu;
    state.counters["huber_wall_s"] = huber_wall;
    state.counters["huber_over_closed_cpu"] = huber_cpu / closed_cpu;
    state.counters["huber_over_closed_wall"] = huber_wall / closed_wall;
    state.counters["huber_solve_s"] = b.timing.value("solve_s", 0.0);
    state.counters["closed_solve_s"] = a.timing.value("solve_s", 0.0);
    const auto& summary = b.model.fit()["solver_summary"];
    if (summary.contains("irls")) state.counters["irls_iterations"] = summary["irls"]["iterations"].get<double>();
    double load[1] = {0};
    if (getloadavg(load, 1) == 1) state.counters["load_1min"] = load[0];
  }
}
BENCHMARK(BM_HuberIrlsOverClosedForm)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

// Issue 18, must-show 5: the multi-step fit of the recommended lift (153 regressors) on the 400k
// pairs, H = 50, against the closed form of the same run. Every window (stride 1) would cost
// ~1.4e12 flops per evaluation: the bench takes every 100th start (4,000 windows) and a capped
// number of iterations, and reports the time per L-BFGS iteration; the cost scales with windows.
void BM_MultiStep400k(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
  const int stride = static_cast<int>(state.range(0)), iterations = static_cast<int>(state.range(1));
  nlohmann::json base = {{"method", "edmdc"}, {"dictionary", Lift("recommended")},
                         {"regularization", {{"type", "ridge"}, {"lambda", 3e-11}}}};
  const IdentifyConfig closed = IdentifyConfig::FromJson(base, "bench.json");
  base.update({{"objective", "multi_step"}, {"horizon", 50}, {"stride", stride},
               {"lbfgs", {{"max_iterations", iterations}}}});
  const IdentifyConfig multi = IdentifyConfig::FromJson(base, "bench.json");
  for (auto _ : state) {
    double c0 = CpuSeconds();
    const IdentifyResult a = Identify(Data400k(), closed);
    const double closed_cpu = CpuSeconds() - c0;
    c0 = CpuSeconds();
    const IdentifyResult b = Identify(Data400k(), multi);
    const double multi_cpu = CpuSeconds() - c0;
    benchmark::DoNotOptimize(a.model.A().data());
    benchmark::DoNotOptimize(b.model.A().data());
    const auto& ms = b.model.fit()["multi_step"];
    const double its = ms["lbfgs"]["iterations"].get<double>();
    state.counters["closed_form_cpu_s"] = closed_cpu;
    state.counters["multi_step_cpu_s"] = multi_cpu;
    state.counters["multi_step_solve_s"] = b.timing.value("solve_s", 0.0) - a.timing.value("solve_s", 0.0);
    state.counters["windows"] = ms["windows"].get<double>();
    state.counters["lbfgs_iterations"] = its;
    state.counters["converged"] = ms["lbfgs"]["converged"].get<bool>() ? 1 : 0;
    state.counters["cpu_s_per_iteration"] = (multi_cpu - closed_cpu) / std::max(1.0, its);
    double load[1] = {0};
    if (getloadavg(load, 1) == 1) state.counters["load_1min"] = load[0];
  }
}
BENCHMARK(BM_MultiStep400k)->Args({100, 20})->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace
