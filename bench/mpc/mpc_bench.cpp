// Solve times of the MPC guidance over the paper flight (docs/model.md §4 waypoints, the paper's
// sinusoidal disturbance, 40 s, 800 solves at the 0.05 s MPC step), for horizons N = 10, 20, 40.
// One benchmark iteration is one whole flight; the counters are per-solve statistics:
//   median_ms, p99_ms, max_ms   wall time of the Ipopt calls
//   cpu_median_ms, cpu_p99_ms   process CPU time of the same calls
//   iterations_median, iterations_max, fallbacks
// Run: build/bench/mpc/bench_mpc --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "wayguide/mpc/mpc_guidance.hpp"
#include "wayguide/sim/disturbances.hpp"
#include "wayguide/sim/simulator.hpp"

namespace {

using namespace wayguide;

SimulationConfig paper_flight() {
  SimulationConfig c;
  const double h = M_PI / 6.0;
  c.waypoints = {{Vector3(0, 0, 1), h},
                 {Vector3(0, 1, 1), h},
                 {Vector3(1, 1, 1), h},
                 {Vector3(1, 0, 1), h},
                 {Vector3(1, 0, 0), h}};
  return c;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(pos);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

void fly(benchmark::State& state, bool offset_free) {
  const SimulationConfig c = paper_flight();
  mpc::MpcParams p = offset_free ? mpc::MpcParams::offset_free() : mpc::MpcParams{};
  p.horizon = static_cast<int>(state.range(0));
  mpc::MpcGuidance guidance(p, ReducedModelGains{}, {c.vehicle.mass, c.vehicle.gravity, c.step},
                            c.environment, offset_free ? "mpc-do" : "mpc");
  SinusoidalDisturbance disturbance = SinusoidalDisturbance::paper();
  std::vector<double> wall, cpu, iterations;
  double fallbacks = 0.0;
  for (auto _ : state) {
    const RunResult r = simulate(c, guidance, disturbance);
    benchmark::DoNotOptimize(r.metrics.rms_tracking_error_m);
    for (const mpc::SolveRecord& s : guidance.solve_log()) {
      wall.push_back(s.solve_time_ms);
      cpu.push_back(s.cpu_time_ms);
      iterations.push_back(s.iterations);
    }
    fallbacks += static_cast<double>(guidance.fallbacks());
    state.counters["rms_m"] = r.metrics.rms_tracking_error_m;
  }
  state.counters["solves"] = static_cast<double>(wall.size());
  state.counters["median_ms"] = quantile(wall, 0.5);
  state.counters["p99_ms"] = quantile(wall, 0.99);
  state.counters["max_ms"] = *std::max_element(wall.begin(), wall.end());
  state.counters["cpu_median_ms"] = quantile(cpu, 0.5);
  state.counters["cpu_p99_ms"] = quantile(cpu, 0.99);
  state.counters["iterations_median"] = quantile(iterations, 0.5);
  state.counters["iterations_max"] = *std::max_element(iterations.begin(), iterations.end());
  state.counters["fallbacks"] = fallbacks;
}

void BM_MpcPaperFlight(benchmark::State& state) { fly(state, false); }
void BM_MpcDoPaperFlight(benchmark::State& state) { fly(state, true); }

BENCHMARK(BM_MpcPaperFlight)->Arg(10)->Arg(20)->Arg(40)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_MpcDoPaperFlight)->Arg(20)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
