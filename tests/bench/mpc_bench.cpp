// Koopman MPC in real time (issue 21): the 2-DoF paper arm with the 50 N·m limit
// (problems/mpc_2dof.json), N_p = 20 at a 1 ms MPC period (40 QP variables), the model identified
// once from data on the arm outside the timing. Each timed iteration is one closed loop of
// `t_final` seconds through sim::Simulate; the counters are the controller's own per-update
// record (KoopmanMpc::stats(), the numbers of the run report's `timing`):
//   median_us, p99_us, max_us   wall time per update, the whole update (lift, linear term, the
//                               unconstrained optimum, the active-set guesses, minqp when they fail)
//   p99_over_period             the real-time target is <= 0.25
//   cpu_median_us, cpu_p99_us, cpu_p99_over_period  the same on the thread's CPU clock (a shared,
//                               loaded machine preempts the solve: the wall p99 then measures the queue)
//   iterations                  mean solver iterations per update; fallbacks: updates that fell back
//   unconstrained, active_set   fractions of the updates settled without minqp (KoopmanMpc::Solve)
// One benchmark per ALGLIB algorithm, box bounds only and with joint-angle bounds (general linear
// constraints: QuickQP does not take them).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "koopctl/app/tune.hpp"
#include "koopctl/control/controllers/koopman_mpc.hpp"
#include "koopctl/io/problem.hpp"
#include "koopctl/sim/simulation.hpp"

namespace {

using namespace koopctl;

io::Problem LoadMpc(std::vector<std::string> overrides) {
  io::LoadOptions load;
  load.only = {"koopman_mpc"};
  load.build_model = [](ConfigNode& recipe, const model::ManipulatorPlant& plant, const sim::SimOptions& integration) {
    return std::make_shared<const koopman::KoopmanModel>(
        koopman::KoopmanModel::FromJson(app::RunModelRecipe(recipe, plant, integration), recipe.Location()));
  };
  overrides.push_back("simulation.t_final=5");
  return io::LoadProblem(std::string(KOOPCTL_SOURCE_DIR) + "/problems/mpc_2dof.json", overrides, load);
}

double Quantile(std::vector<double> v, double p) {
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::ceil(p * static_cast<double>(v.size()))) - 1);
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

void RunMpc(benchmark::State& state, const std::string& solver, bool output_bounds) {
  std::vector<std::string> overrides{"controllers.koopman_mpc.solver=" + solver};
  // Joint-angle bounds the reference (amplitude 1) stays inside, which the initial transient of
  // joint 1 (from pi/2) presses against.
  if (output_bounds) overrides.push_back(R"(controllers.koopman_mpc.output_bounds={"lower": -1.2, "upper": 1.7})");
  io::Problem p = LoadMpc(overrides);
  auto& mpc = dynamic_cast<control::KoopmanMpc&>(*p.controllers.at(0).controller);
  std::vector<double> times, cpu;
  double iterations = 0, fallbacks = 0, updates = 0, unconstrained = 0, active_set = 0;
  for (auto _ : state) {
    const sim::SimResult r = sim::Simulate(*p.plant, mpc, *p.reference, *p.disturbance, p.initial_state, p.simulation, {});
    if (r.status != sim::SimStatus::kOk) state.SkipWithError("the closed loop diverged");
    const control::MpcStats& s = mpc.stats();
    times.insert(times.end(), s.solve_seconds.begin(), s.solve_seconds.end());
    cpu.insert(cpu.end(), s.solve_cpu_seconds.begin(), s.solve_cpu_seconds.end());
    iterations += static_cast<double>(s.iterations_total);
    fallbacks += static_cast<double>(s.fallbacks);
    updates += static_cast<double>(s.updates);
    unconstrained += static_cast<double>(s.unconstrained);
    active_set += static_cast<double>(s.active_set);
  }
  const double period = mpc.params().period.value_or(1e-3);
  state.counters["median_us"] = 1e6 * Quantile(times, 0.5);
  state.counters["p99_us"] = 1e6 * Quantile(times, 0.99);
  state.counters["max_us"] = 1e6 * *std::max_element(times.begin(), times.end());
  state.counters["p99_over_period"] = Quantile(times, 0.99) / period;
  state.counters["cpu_median_us"] = 1e6 * Quantile(cpu, 0.5);
  state.counters["cpu_p99_us"] = 1e6 * Quantile(cpu, 0.99);
  state.counters["cpu_p99_over_period"] = Quantile(cpu, 0.99) / period;
  state.counters["iterations"] = iterations / updates;
  state.counters["fallbacks"] = fallbacks;
  state.counters["updates"] = updates;
  state.counters["unconstrained"] = unconstrained / updates;
  state.counters["active_set"] = active_set / updates;
}

void BM_MpcQuickQp(benchmark::State& state) { RunMpc(state, "quickqp", false); }
void BM_MpcBleic(benchmark::State& state) { RunMpc(state, "bleic", false); }
void BM_MpcDenseAul(benchmark::State& state) { RunMpc(state, "dense_aul", false); }
void BM_MpcBleicOutputBounds(benchmark::State& state) { RunMpc(state, "bleic", true); }
void BM_MpcDenseIpm(benchmark::State& state) { RunMpc(state, "dense_ipm", false); }
void BM_MpcDenseAulOutputBounds(benchmark::State& state) { RunMpc(state, "dense_aul", true); }
void BM_MpcDenseIpmOutputBounds(benchmark::State& state) { RunMpc(state, "dense_ipm", true); }
BENCHMARK(BM_MpcQuickQp)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_MpcBleic)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_MpcDenseAul)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_MpcBleicOutputBounds)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_MpcDenseIpm)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_MpcDenseAulOutputBounds)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_MpcDenseIpmOutputBounds)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
