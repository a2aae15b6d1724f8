// Speed of the common simulator: one closed-loop step (plant RK4, inner loops, reference filter,
// supervisor, AGSMC; logging off) and the whole 40 s paper flight.
#include <benchmark/benchmark.h>

#include "wayguide/guidance/agsmc.hpp"
#include "wayguide/scenario/scenario.hpp"
#include "wayguide/sim/disturbances.hpp"
#include "wayguide/sim/simulator.hpp"

namespace {

using namespace wayguide;

// The paper flight at a given length: steps/s = time per closed-loop step.
void BM_PaperFlight(benchmark::State& state) {
  scenario::Scenario sc = scenario::paper_scenario();
  sc.sim.end.duration = static_cast<double>(state.range(0));
  const auto steps = static_cast<std::int64_t>(sc.sim.end.duration / sc.sim.step);
  for (auto _ : state) {
    AgsmcGuidance guidance(AgsmcParams{}, sc.guidance_model);
    SinusoidalDisturbance disturbance = SinusoidalDisturbance::paper();
    RunResult r = simulate(sc.sim, guidance, disturbance);
    benchmark::DoNotOptimize(r.metrics.rms_tracking_error_m);
  }
  state.SetItemsProcessed(state.iterations() * steps);
  state.counters["ns_per_step"] =
      benchmark::Counter(static_cast<double>(state.iterations() * steps),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PaperFlight)->Arg(40)->Unit(benchmark::kMillisecond);

// One closed-loop step in isolation, with the same pieces simulate() calls.
void BM_ClosedLoopStep(benchmark::State& state) {
  const scenario::Scenario sc = scenario::paper_scenario();
  const MultirotorPlant plant(sc.sim.vehicle);
  const CascadedInnerLoop inner(sc.sim.vehicle, sc.sim.inner_loop);
  ReferenceFilter reference(sc.sim.reference);
  WaypointSupervisor supervisor(sc.sim.waypoints, sc.sim.supervisor);
  AgsmcGuidance guidance(AgsmcParams{}, sc.guidance_model);
  const SinusoidalDisturbance disturbance = SinusoidalDisturbance::paper();
  PerfectMeasurement sensor;
  PlantState s = plant.hover_state(Vector3::Zero(), 0.0);
  reference.reset(Eigen::Vector4d::Zero());
  supervisor.reset(0.0);
  GuidanceInput in;
  in.mission.waypoints = &supervisor.waypoints();
  in.mission.reference_filter = &reference;
  sensor.measure(0.0, s, in);
  in.reference = reference.sample();
  guidance.reset(in);
  std::int64_t k = 0;
  for (auto _ : state) {
    const double t = static_cast<double>(k) * sc.sim.step;
    in.t = t;
    sensor.measure(t, s, in);
    supervisor.update(t, in.r_g, in.heading, reference.sample().eta[3]);
    in.reference = reference.sample();
    const GuidanceCommand cmd = guidance.update(in);
    const InnerLoopOutput out = inner.compute(s, cmd);
    plant.step(t, sc.sim.step, out.rotors, disturbance, s);
    reference.step(supervisor.target(), sc.sim.step);
    benchmark::DoNotOptimize(s);
    if (++k == 4000) {  // restart the flight so the state stays in its normal range
      k = 0;
      s = plant.hover_state(Vector3::Zero(), 0.0);
      reference.reset(Eigen::Vector4d::Zero());
      supervisor.reset(0.0);
      guidance.reset(in);
    }
  }
}
BENCHMARK(BM_ClosedLoopStep);

// The plant's RK4 step alone.
void BM_PlantRk4Step(benchmark::State& state) {
  const VehicleParams v;
  const MultirotorPlant plant(v);
  const NoDisturbance none;
  PlantState s = plant.hover_state(Vector3::Zero(), 0.0);
  RotorCommand cmd;
  cmd.speed.fill(v.hover_rotor_speed());
  double t = 0.0;
  for (auto _ : state) {
    plant.step(t, 0.01, cmd, none, s);
    t += 0.01;
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_PlantRk4Step);

}  // namespace

BENCHMARK_MAIN();
