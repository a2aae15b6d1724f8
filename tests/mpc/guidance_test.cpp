// Closed-loop flights of the MPC guidance in the common simulator. Configurations are built from
// the core structs (paper defaults) with the waypoints of docs/model.md §4.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "wayguide/guidance/agsmc.hpp"
#include "wayguide/mpc/mpc_guidance.hpp"
#include "wayguide/sim/disturbances.hpp"
#include "wayguide/sim/simulator.hpp"

namespace wayguide::mpc {
namespace {

SimulationConfig paper_config(double duration) {
  SimulationConfig c;
  const double h = M_PI / 6.0;
  c.waypoints = {{Vector3(0, 0, 1), h},
                 {Vector3(0, 1, 1), h},
                 {Vector3(1, 1, 1), h},
                 {Vector3(1, 0, 1), h},
                 {Vector3(1, 0, 0), h}};
  c.end.duration = duration;
  return c;
}

MpcVehicle vehicle_of(const SimulationConfig& c) {
  return MpcVehicle{c.vehicle.mass, c.vehicle.gravity, c.step};
}

/// `p` with the solver's CPU-time safety net lifted. These flights test what the MPC computes,
/// not how fast: under the sanitizers or on a loaded machine one solve can take more than the
/// default 0.5 s of process CPU time, and a cap that fires makes the flight machine-dependent.
/// The cap's own behaviour is tested with a cap set on purpose.
MpcParams untimed(MpcParams p = MpcParams{}) {
  p.solver.max_cpu_time = 1.0e3;
  return p;
}

std::map<std::string, double> stats(const RunResult& r) {
  return {r.metrics.guidance_statistics.begin(), r.metrics.guidance_statistics.end()};
}

bool flew_through(MissionStatus s) {
  return s == MissionStatus::Completed || s == MissionStatus::TimedOut;
}

/// The commanded tilt of the inner position loop, atan(‖a_xy‖ / (g + a_z)) with
/// a = K3 (r̄ − r) − K4 ṙ, at every simulation step.
class CommandedTilt final : public StepObserver {
 public:
  explicit CommandedTilt(const SimulationConfig& c)
      : K3_(c.inner_loop.K3), K4_(c.inner_loop.K4), g_(c.vehicle.gravity) {}
  void on_step(const StepRecord& r) override {
    const Vector3 a =
        K3_.cwiseProduct(r.command.position_g - r.state.r_g) - K4_.cwiseProduct(r.state.v_g);
    max_ = std::max(max_, std::atan2(a.head<2>().norm(), g_ + a.z()));
  }
  double max() const { return max_; }

 private:
  Vector3 K3_, K4_;
  double g_;
  double max_ = 0.0;
};

TEST(MpcGuidance, TracksAtLeastAsWellAsUnsupervisedWithoutDisturbance) {
  const SimulationConfig c = paper_config(20.0);
  NoDisturbance none;
  UnsupervisedGuidance unsupervised;
  MpcGuidance mpc(untimed(), ReducedModelGains{}, vehicle_of(c), c.environment);
  const RunResult u = simulate(c, unsupervised, none);
  const RunResult m = simulate(c, mpc, none);
  ASSERT_TRUE(flew_through(m.status)) << m.reason;
  EXPECT_GE(m.metrics.waypoints_reached, u.metrics.waypoints_reached);
  EXPECT_LE(m.metrics.rms_tracking_error_m, u.metrics.rms_tracking_error_m);
  EXPECT_LE(m.metrics.rms_heading_error_rad, u.metrics.rms_heading_error_rad);
  // The defaults leave every constraint inactive on this flight: the tilt stays far below 0.6 rad.
  EXPECT_LT(m.metrics.max_tilt_rad, 0.2);
}

TEST(MpcGuidance, OffsetFreeVariantBeatsMpcUnderThePaperDisturbance) {
  const SimulationConfig c = paper_config(40.0);
  SinusoidalDisturbance disturbance = SinusoidalDisturbance::paper();
  MpcGuidance mpc(untimed(), ReducedModelGains{}, vehicle_of(c), c.environment, "mpc");
  MpcGuidance mpc_do(untimed(MpcParams::offset_free()), ReducedModelGains{}, vehicle_of(c),
                     c.environment, "mpc-do");
  const RunResult m = simulate(c, mpc, disturbance);
  const RunResult d = simulate(c, mpc_do, disturbance);
  ASSERT_EQ(m.status, MissionStatus::Completed) << m.reason;
  ASSERT_EQ(d.status, MissionStatus::Completed) << d.reason;
  EXPECT_LT(d.metrics.rms_tracking_error_m, m.metrics.rms_tracking_error_m);
  EXPECT_LT(d.metrics.rms_tracking_error_after_first_waypoint_m,
            m.metrics.rms_tracking_error_after_first_waypoint_m);
  // The estimate is of the right size: 0.2 N on 1 kg through K3 = 3 is 0.067 m input-referred.
  EXPECT_GT(mpc_do.disturbance_estimate().head<3>().cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LT(mpc_do.disturbance_estimate().head<3>().cwiseAbs().maxCoeff(), 0.2);
}

TEST(MpcGuidance, CommandedTiltStaysWithinATightLimit) {
  // A 3 m sideways step with a fast reference: with the default limit the commands tilt well
  // past 0.08 rad.
  SimulationConfig c;
  c.waypoints = {{Vector3(3.0, 0.0, 0.0), 0.0}};
  c.reference.pole = 2.5;
  c.end.duration = 6.0;
  NoDisturbance none;
  CommandedTilt loose_tilt(c), tight_tilt(c);
  MpcGuidance loose(untimed(), ReducedModelGains{}, vehicle_of(c), c.environment);
  ASSERT_TRUE(flew_through(simulate(c, loose, none, &loose_tilt).status));
  MpcParams p = untimed();
  p.constraints.max_tilt = 0.08;
  MpcGuidance tight(p, ReducedModelGains{}, vehicle_of(c), c.environment);
  const RunResult r = simulate(c, tight, none, &tight_tilt);
  ASSERT_TRUE(flew_through(r.status)) << r.reason;
  EXPECT_GT(loose_tilt.max(), 0.15);
  // The limit holds exactly at each solve; between solves (0.05 s of held command) the
  // commanded acceleration drifts with the state. Tolerance: 0.01 rad (docs/mpc.md).
  EXPECT_LT(tight_tilt.max(), 0.08 + 0.01);
  EXPECT_EQ(stats(r).at("fallbacks"), 0.0);
}

TEST(MpcGuidance, GoesAroundASphereWithTheRequestedClearance) {
  SimulationConfig c;
  c.waypoints = {{Vector3(0, 0, 1), 0.0}, {Vector3(3, 0, 1), 0.0}};
  c.end.mode = EndCondition::Mode::AfterLastWaypoint;
  c.end.hold_time = 0.5;
  c.end.time_limit = 30.0;
  c.environment.obstacles.push_back(SphereObstacle{Vector3(1.5, 0.0, 1.0), 0.4});
  c.environment.vehicle_radius = 0.1;
  c.environment.safety_clearance = 0.1;
  NoDisturbance none;
  UnsupervisedGuidance straight;
  EXPECT_EQ(simulate(c, straight, none).status, MissionStatus::Collided);
  MpcGuidance mpc(untimed(), ReducedModelGains{}, vehicle_of(c), c.environment);
  const RunResult r = simulate(c, mpc, none);
  ASSERT_EQ(r.status, MissionStatus::Completed) << r.reason;
  EXPECT_GE(r.metrics.min_clearance_m, c.environment.safety_clearance);
}

TEST(MpcGuidance, FailingSolvesFallBackAndAreCounted) {
  SimulationConfig c = paper_config(3.0);
  NoDisturbance none;
  MpcParams p;
  p.solver.max_iterations = 0;            // every solve stops before converging
  p.solver.max_consecutive_failures = 0;  // and every MPC step still tries
  MpcGuidance mpc(p, ReducedModelGains{}, vehicle_of(c), c.environment);
  const RunResult r = simulate(c, mpc, none);
  // Flown by the fallback throughout: the status says so, with the count.
  ASSERT_EQ(r.status, MissionStatus::Degraded) << r.reason;
  EXPECT_NE(r.reason.find("fell back on 60 of 60"), std::string::npos) << r.reason;
  const auto s = stats(r);
  EXPECT_EQ(s.at("solves"), 60.0);
  EXPECT_EQ(s.at("skipped_solves"), 0.0);
  EXPECT_EQ(s.at("fallbacks"), 60.0);
  EXPECT_EQ(s.at("iteration_cap_hits"), 60.0);
  EXPECT_EQ(s.at("failed_status.Maximum_Iterations_Exceeded"), 60.0);
  EXPECT_EQ(mpc.health().decisions, 60u);
  EXPECT_EQ(mpc.health().fallbacks, 60u);
  // With no plan ever, the fallback is the reference itself (held over each MPC step), so the
  // flight is the unsupervised one to within the hold.
  UnsupervisedGuidance unsupervised;
  const RunResult u = simulate(c, unsupervised, none);
  EXPECT_NEAR(r.metrics.rms_tracking_error_m, u.metrics.rms_tracking_error_m, 0.01);
  // Allowed every fallback, the same flight keeps its own outcome.
  c.divergence.max_fallback_fraction = 1.0;
  EXPECT_TRUE(flew_through(simulate(c, mpc, none).status));
}

TEST(MpcGuidance, RepeatedFailuresPauseTheSolverAtGrowingIntervals) {
  SimulationConfig c = paper_config(3.0);  // 60 MPC steps
  NoDisturbance none;
  MpcParams p;
  p.solver.max_iterations = 0;
  p.solver.max_consecutive_failures = 5;
  p.solver.max_retry_interval = 8;
  MpcGuidance mpc(p, ReducedModelGains{}, vehicle_of(c), c.environment);
  const RunResult r = simulate(c, mpc, none);
  EXPECT_EQ(r.status, MissionStatus::Degraded) << r.reason;
  // Solves at steps 0–4, then pauses of 1, 2, 4, 8, 8, ... MPC steps between single retries.
  std::vector<int> solved;
  for (std::size_t i = 0; i < mpc.solve_log().size(); ++i)
    if (!mpc.solve_log()[i].skipped) solved.push_back(static_cast<int>(i));
  const std::vector<int> expected = {0, 1, 2, 3, 4, 6, 9, 14, 23, 32, 41, 50, 59};
  EXPECT_EQ(solved, expected);
  const auto s = stats(r);
  EXPECT_EQ(s.at("solves"), 13.0);
  EXPECT_EQ(s.at("skipped_solves"), 47.0);
  EXPECT_EQ(s.at("fallbacks"), 60.0);
  EXPECT_EQ(s.at("failed_status.Skipped_After_Failures"), 47.0);
}

TEST(MpcGuidance, AnAbsurdModelEndsDegradedAfterFewSolves) {
  // Stiffness 1e9: no solve converges within the iteration cap, and each failed solve costs
  // about 0.25 s of CPU at the default cap of 100 iterations. The flight must say that its
  // numbers are the fallback's, and the pauses bound the solver's work. A cap of 20 iterations
  // and three failures before the first pause keep the test short; with the defaults the
  // paper's 40 s flight calls Ipopt on 22 of its 800 MPC steps (docs/mpc.md, "Faults").
  SimulationConfig c = paper_config(1.0);
  NoDisturbance none;
  ReducedModelGains absurd;
  absurd.stiffness.setConstant(1.0e9);
  MpcParams p = untimed();  // the iteration cap ends each solve, not the clock
  p.solver.max_consecutive_failures = 3;
  p.solver.max_iterations = 20;
  MpcGuidance mpc(p, absurd, vehicle_of(c), c.environment);
  const RunResult r = simulate(c, mpc, none);
  ASSERT_EQ(r.status, MissionStatus::Degraded) << r.reason;
  const auto s = stats(r);
  EXPECT_EQ(s.at("solves") + s.at("skipped_solves"), 20.0);
  EXPECT_LE(s.at("solves"), 6.0);  // steps 0, 1, 2, 4, 7, 12 at most
  EXPECT_GT(s.at("fallbacks"), 10.0);
}

TEST(MpcGuidance, ACpuCapOfAlmostZeroIsCountedAndTheRunFliesToItsEnd) {
  SimulationConfig c = paper_config(2.0);
  NoDisturbance none;
  MpcParams p;
  p.solver.max_cpu_time = 1e-9;
  MpcGuidance mpc(p, ReducedModelGains{}, vehicle_of(c), c.environment);
  const RunResult r = simulate(c, mpc, none);
  const auto s = stats(r);
  EXPECT_GT(s.at("cpu_cap_hits"), 0.0);
  EXPECT_GE(s.at("fallbacks"), s.at("cpu_cap_hits"));
  // The run flies to its end; degraded where most MPC steps fell back.
  const double decisions = s.at("solves") + s.at("skipped_solves");
  if (s.at("fallbacks") > 0.5 * decisions) EXPECT_EQ(r.status, MissionStatus::Degraded) << r.reason;
  else EXPECT_TRUE(flew_through(r.status)) << r.reason;
}

TEST(MpcGuidance, IsDeterministicAfterReset) {
  SimulationConfig c = paper_config(2.0);
  SinusoidalDisturbance disturbance = SinusoidalDisturbance::paper();
  MpcGuidance mpc(untimed(MpcParams::offset_free()), ReducedModelGains{}, vehicle_of(c),
                  c.environment);
  const RunResult a = simulate(c, mpc, disturbance);
  std::vector<int> iterations_a;
  for (const SolveRecord& s : mpc.solve_log()) iterations_a.push_back(s.iterations);
  const RunResult b = simulate(c, mpc, disturbance);
  std::vector<int> iterations_b;
  for (const SolveRecord& s : mpc.solve_log()) iterations_b.push_back(s.iterations);
  EXPECT_EQ(a.metrics.rms_tracking_error_m, b.metrics.rms_tracking_error_m);
  EXPECT_EQ(a.metrics.command_total_variation, b.metrics.command_total_variation);
  EXPECT_EQ(iterations_a, iterations_b);
}

TEST(MpcGuidance, ReportsTheStatisticsOfMetricsJson) {
  SimulationConfig c = paper_config(1.0);
  NoDisturbance none;
  MpcGuidance mpc(untimed(), ReducedModelGains{}, vehicle_of(c), c.environment);
  const auto s = stats(simulate(c, mpc, none));
  for (const char* key : {"solve_time_ms.median", "solve_time_ms.p95", "solve_time_ms.p99",
                          "solve_time_ms.max", "iterations_median", "fallbacks"}) {
    ASSERT_EQ(s.count(key), 1u) << key;
    EXPECT_TRUE(std::isfinite(s.at(key))) << key;
  }
  EXPECT_LE(s.at("solve_time_ms.median"), s.at("solve_time_ms.p95"));
  EXPECT_LE(s.at("solve_time_ms.p99"), s.at("solve_time_ms.max"));
  EXPECT_EQ(s.at("solves"), 20.0);
}

TEST(MpcGuidance, RejectsWhatItCannotRepresent) {
  SimulationConfig c = paper_config(1.0);
  MpcVehicle v = vehicle_of(c);
  v.guidance_step = 0.03;  // 0.05 s is not a multiple
  EXPECT_THROW(MpcGuidance(MpcParams{}, ReducedModelGains{}, v, c.environment),
               std::invalid_argument);
  Environment boxes;
  boxes.obstacles.push_back(BoxObstacle{Vector3(0, 0, 0), Vector3(1, 1, 1)});
  EXPECT_THROW(MpcGuidance(MpcParams{}, ReducedModelGains{}, vehicle_of(c), boxes),
               std::invalid_argument);
  MpcParams ignore;
  ignore.constraints.ignore_boxes = true;
  EXPECT_NO_THROW(MpcGuidance(ignore, ReducedModelGains{}, vehicle_of(c), boxes));
  MpcParams no_hover;
  no_hover.constraints.max_thrust = 9.0;  // below m g
  EXPECT_THROW(MpcGuidance(no_hover, ReducedModelGains{}, vehicle_of(c), c.environment),
               std::invalid_argument);
}

}  // namespace
}  // namespace wayguide::mpc
