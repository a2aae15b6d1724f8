#pragma once
/// @file
/// The common simulator: the 6-DOF plant, the paper's inner loops, a disturbance, the reference
/// filter and waypoint supervisor, and one guidance law, stepped together at T (docs/model.md §1–§4).
/// Every guidance law runs against the same configuration, so their results compare.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wayguide/control/inner_loop.hpp"
#include "wayguide/fields.hpp"
#include "wayguide/guidance/guidance.hpp"
#include "wayguide/sim/environment.hpp"
#include "wayguide/sim/metrics.hpp"
#include "wayguide/vehicle/disturbance.hpp"
#include "wayguide/vehicle/params.hpp"
#include "wayguide/vehicle/plant.hpp"

namespace wayguide {

/// How a run ended.
enum class MissionStatus {
  Completed,     ///< every waypoint reached (and held, where the mission asks)
  TimedOut,      ///< the time ran out before every waypoint was reached
  Diverged,      ///< non-finite state or command, or an error beyond its bound
  Collided,      ///< the vehicle's sphere touched an obstacle
  SolverFailed,  ///< the guidance's solver failed beyond its fallback
  /// The flight ran to its end (completed or timed out) but the guidance's solver fell back on
  /// more than `DivergenceParams::max_fallback_fraction` of its decisions: the numbers are those
  /// of the fallback, not of the law. The reason gives the count and the outcome otherwise.
  Degraded,
};
const char* to_string(MissionStatus status);

/// When a flight ends.
struct EndCondition {
  enum class Mode {
    FixedDuration,      ///< run `duration` s (the paper's 40 s)
    AfterLastWaypoint,  ///< stop `hold_time` s after the last waypoint, fail at `time_limit`
  };
  Mode mode = Mode::FixedDuration;
  double duration = 40.0;     ///< s
  double hold_time = 2.0;     ///< s
  double time_limit = 120.0;  ///< s

  /// The longest the flight can last, s: its fixed duration or its time limit.
  double horizon() const { return mode == Mode::FixedDuration ? duration : time_limit; }
};

/// Bounds past which a run is declared diverged.
struct DivergenceParams {
  double max_tracking_error = 3.0;  ///< ‖r − η_{1:3}‖ bound, m
  double max_tilt = 1.3;            ///< bound on the angle between z_b and z_g, rad
  /// A run that ends completed or timed out is reported degraded instead when its guidance fell
  /// back on more than this fraction of its solver decisions (Guidance::health()), in [0, 1].
  double max_fallback_fraction = 0.5;

  /// The fields, once (wayguide/fields.hpp): file keys, units, rules and meanings, from which
  /// SimulationConfig::validate(), the scenario reader and the table in docs/scenarios.md follow.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"max_tracking_error", "m", "`‖r − η_{1:3}‖` past this ends the run `diverged`",
             FieldRule::Positive},
            self.max_tracking_error);
    v.field({"max_tilt", "rad", "the same for the angle between z_b and z_g", FieldRule::Positive},
            self.max_tilt);
    v.field({"max_fallback_fraction", "",
             "a run that would end `completed` or `timed_out` ends `degraded` when its "
             "guidance's solver (the MPC's Ipopt) fell back on more than this fraction of its "
             "decisions; laws without a solver are never degraded",
             FieldRule::Fraction},
            self.max_fallback_fraction);
  }
};

/// What the guidance sees: the true state, or a corrupted one (noise, delay).
class MeasurementModel {
 public:
  virtual ~MeasurementModel() = default;
  /// Position, velocity, heading and heading rate as seen by the guidance at `t`.
  virtual void measure(double t, const PlantState& truth, GuidanceInput& out) = 0;
  virtual void reset(std::uint64_t seed) { (void)seed; }
};

/// The ideal measurement: the true state.
class PerfectMeasurement final : public MeasurementModel {
 public:
  void measure(double t, const PlantState& truth, GuidanceInput& out) override;
};

struct SimulationConfig {
  double step = 0.01;     ///< T, s: plant RK4, inner loops and guidance all run at this step
  VehicleParams vehicle;  ///< the plant
  std::optional<VehicleParams>
      controller_vehicle;  ///< what the inner loops believe (default: the plant)
  InnerLoopGains inner_loop;
  ReferenceFilterParams reference;
  SupervisorParams supervisor;
  std::vector<Waypoint> waypoints;
  /// Where the reference starts: at rest at this position and heading. The vehicle starts there
  /// too, in hover trim, unless the initial_* offsets below say otherwise.
  Vector3 initial_position = Vector3::Zero();  ///< m
  double initial_heading = 0.0;                ///< rad
  /// The vehicle starts at initial_position + this, m (ground frame).
  Vector3 initial_position_offset = Vector3::Zero();
  Vector3 initial_velocity = Vector3::Zero();  ///< v_g(0), m/s (ground frame)
  /// 1-2-3 angles of D^{b/g}(0), rad; the third is the vehicle's heading. Unset: level, at
  /// initial_heading.
  std::optional<Vector3> initial_attitude;
  Vector3 initial_rates = Vector3::Zero();  ///< ω_b(0), rad/s (body frame)
  EndCondition end;
  DivergenceParams divergence;
  Environment environment;
  std::uint64_t seed = 1;

  /// Throws std::invalid_argument naming the field and the bad value.
  void validate() const;
};

/// One row of the time series (logged before the step is applied).
struct StepRecord {
  double t = 0.0;
  PlantState state;
  Vector3 euler = Vector3::Zero();  ///< 1-2-3 angles of D^{b/g}, rad
  GuidanceCommand command;
  ReferenceSample reference;
  /// The guidance law's signals (Guidance::signals(), valid while the flight runs) and their
  /// values.
  const std::vector<SignalInfo>* signal_info = nullptr;
  SignalValues signals;
  std::size_t active_waypoint = 0;
  RotorCommand rotors;
  /// What the guidance saw at t (its measurement model's output); set only when the flight has a
  /// measurement model, so that the record of an ideal flight is what it always was.
  bool has_measurement = false;
  Vector3 measured_r_g = Vector3::Zero();  ///< m
  Vector3 measured_v_g = Vector3::Zero();  ///< m/s
  double measured_heading = 0.0;           ///< rad
  double measured_heading_rate = 0.0;      ///< rad/s
};

/// Receives every step (the CSV writer is one).
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void on_step(const StepRecord& record) = 0;
};

struct RunResult {
  MissionStatus status = MissionStatus::Completed;
  std::string reason;
  RunMetrics metrics;
};

/// The plant state at t = 0: hover trim at initial_position and initial_heading, moved by the
/// configuration's initial offset, velocity, attitude and rates.
PlantState initial_plant_state(const SimulationConfig& config);

/// The angle between z_b and z_g of the attitude with these 1-2-3 angles, rad.
double initial_tilt(const Vector3& angles123);

/// Runs one flight. The guidance, disturbance and measurement are reset at the start; the same
/// configuration and seed give the same result bit for bit. Never throws for what happens in
/// flight: a non-finite value or a failed solver ends the run with its status.
RunResult simulate(const SimulationConfig& config, Guidance& guidance, Disturbance& disturbance,
                   StepObserver* observer = nullptr, MeasurementModel* measurement = nullptr);

}  // namespace wayguide
