#include "wayguide/sim/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "wayguide/sim/metrics.hpp"

namespace wayguide {

const char* to_string(MissionStatus status) {
  switch (status) {
    case MissionStatus::Completed:
      return "completed";
    case MissionStatus::TimedOut:
      return "timed_out";
    case MissionStatus::Diverged:
      return "diverged";
    case MissionStatus::Collided:
      return "collided";
    case MissionStatus::SolverFailed:
      return "solver_failed";
    case MissionStatus::Degraded:
      return "degraded";
  }
  return "unknown";
}

double initial_tilt(const Vector3& angles123) {
  return std::acos(std::clamp(dcm_from_angles123(angles123)(2, 2), -1.0, 1.0));
}

PlantState initial_plant_state(const SimulationConfig& config) {
  // Rotors at hover trim (thrust m g, no torque) and inner loops without memory, as the paper
  // starts; only what the configuration names moves off that trim, so a default start is the
  // paper's bit for bit.
  PlantState s =
      MultirotorPlant(config.vehicle).hover_state(config.initial_position, config.initial_heading);
  if (!config.initial_position_offset.isZero(0.0)) s.r_g += config.initial_position_offset;
  s.v_g = config.initial_velocity;
  if (config.initial_attitude) s.D_bg = dcm_from_angles123(*config.initial_attitude);
  s.w_b = config.initial_rates;
  return s;
}

void PerfectMeasurement::measure(double /*t*/, const PlantState& truth, GuidanceInput& out) {
  out.r_g = truth.r_g;
  out.v_g = truth.v_g;
  out.D_bg = truth.D_bg;
  out.w_b = truth.w_b;
  const HeadingMeasurement h = measure_heading(truth);
  out.heading = h.heading;
  out.heading_rate = h.heading_rate;
}

void SimulationConfig::validate() const {
  const auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  if (!(std::isfinite(step) && step > 0.0)) {
    std::ostringstream msg;
    msg << "simulation.step must be > 0, got " << step;
    fail(msg.str());
  }
  vehicle.validate();
  if (controller_vehicle) controller_vehicle->validate();
  inner_loop.validate();
  reference.validate();
  if (reference.limited()) {
    // The reference's acceleration must be within what the vehicle can fly: a tilt of
    // asin(a/g) at most (an acceleration of a in any direction, against gravity) and a thrust
    // of m (g + a) at most.
    const double g = vehicle.gravity;
    const double a = reference.max_acceleration;
    const double max_thrust =
        4.0 * vehicle.rotor.thrust_coefficient * vehicle.rotor.max_speed * vehicle.rotor.max_speed;
    if (!(a < g && std::asin(a / g) < divergence.max_tilt)) {
      std::ostringstream msg;
      msg << "reference.max_acceleration = " << a << " m/s² asks for a tilt of "
          << (a < g ? std::asin(a / g) : 1.5707963267948966)
          << " rad, not below divergence.max_tilt = " << divergence.max_tilt
          << " rad (and must be below gravity, " << g << " m/s²)";
      fail(msg.str());
    }
    if (!(vehicle.mass * (g + a) < max_thrust)) {
      std::ostringstream msg;
      msg << "reference.max_acceleration = " << a << " m/s² asks for a thrust of "
          << vehicle.mass * (g + a) << " N, more than the rotors' " << max_thrust << " N";
      fail(msg.str());
    }
  }
  supervisor.validate();
  if (waypoints.empty()) fail("the waypoint list is empty");
  if (!initial_position.allFinite() || !std::isfinite(initial_heading))
    fail("the initial position and heading must be finite");
  if (!initial_position_offset.allFinite() || !initial_velocity.allFinite() ||
      !initial_rates.allFinite() || (initial_attitude && !initial_attitude->allFinite()))
    fail("the initial position offset, velocity, attitude and rates must be finite");
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (end.mode == EndCondition::Mode::FixedDuration && !positive(end.duration))
    fail("simulation.duration must be > 0");
  if (end.mode == EndCondition::Mode::AfterLastWaypoint &&
      (!positive(end.time_limit) || !(std::isfinite(end.hold_time) && end.hold_time >= 0.0)))
    fail("simulation.time_limit must be > 0 and simulation.hold_time >= 0");
  validate_fields(divergence, "divergence");
  // A flight that starts beyond a divergence bound would end at its first step.
  if (!(initial_position_offset.norm() < divergence.max_tracking_error)) {
    std::ostringstream msg;
    msg << "simulation.initial_position_offset (" << initial_position_offset.norm()
        << " m) must be shorter than divergence.max_tracking_error = "
        << divergence.max_tracking_error << " m";
    fail(msg.str());
  }
  if (initial_attitude) {
    const double tilt = initial_tilt(*initial_attitude);
    if (!(tilt < divergence.max_tilt)) {
      std::ostringstream msg;
      msg << "simulation.initial_attitude tilts the vehicle by " << tilt
          << " rad, not below divergence.max_tilt = " << divergence.max_tilt << " rad";
      fail(msg.str());
    }
  }
  environment.validate();
}

namespace {

std::string describe_waypoint(const std::vector<Waypoint>& w, std::size_t i, double closest) {
  std::ostringstream msg;
  msg << "waypoint " << i + 1 << " of " << w.size() << " (" << w[i].position_g.x() << ", "
      << w[i].position_g.y() << ", " << w[i].position_g.z() << ", heading " << w[i].heading
      << ") not reached; closest approach " << closest << " m";
  return msg.str();
}

// Angle between z_b and z_g; D33 = cos(tilt).
double tilt_of(const PlantState& s) { return std::acos(std::clamp(s.D_bg(2, 2), -1.0, 1.0)); }

// The observer's record of one step: the state, the command and what the guidance saw.
void fill_record(StepRecord& record, double t, const PlantState& state,
                 const GuidanceCommand& command, const GuidanceInput& input,
                 const RotorCommand& rotors, bool has_measurement) {
  record.t = t;
  record.state = state;
  record.euler = angles123_from_dcm(state.D_bg);
  record.command = command;
  record.reference = input.reference;
  record.rotors = rotors;
  record.has_measurement = has_measurement;
  record.measured_r_g = input.r_g;
  record.measured_v_g = input.v_g;
  record.measured_heading = input.heading;
  record.measured_heading_rate = input.heading_rate;
}

// How a run ends before its last step, and why.
struct Ending {
  MissionStatus status;
  std::string reason;
};

// The state after a plant step at t_next against the divergence bounds and the obstacles.
std::optional<Ending> ending_after_step(const SimulationConfig& config, const PlantState& state,
                                        const Vector3& reference_position, double cos_max_tilt,
                                        bool check_clearance, double t_next) {
  std::ostringstream msg;
  if (!state.all_finite()) {
    msg << "the plant state became non-finite at t = " << t_next << " s";
    return Ending{MissionStatus::Diverged, msg.str()};
  }
  if (const double e = (state.r_g - reference_position).norm();
      e > config.divergence.max_tracking_error) {
    msg << "tracking error " << e
        << " m exceeds divergence.max_tracking_error = " << config.divergence.max_tracking_error
        << " m at t = " << t_next << " s";
    return Ending{MissionStatus::Diverged, msg.str()};
  }
  if (state.D_bg(2, 2) < cos_max_tilt) {
    msg << "tilt " << tilt_of(state)
        << " rad exceeds divergence.max_tilt = " << config.divergence.max_tilt
        << " rad at t = " << t_next << " s";
    return Ending{MissionStatus::Diverged, msg.str()};
  }
  if (check_clearance && config.environment.clearance(state.r_g) <= 0.0) {
    msg << "collision at t = " << t_next << " s at (" << state.r_g.x() << ", " << state.r_g.y()
        << ", " << state.r_g.z() << ")";
    return Ending{MissionStatus::Collided, msg.str()};
  }
  return std::nullopt;
}

// The status of a run flown to its last step (`finished` false) or ended early, with what the
// guidance says of it: what ran away in a diverged run, its solver's fallbacks in a flown one.
void conclude(RunResult& result, bool finished, const WaypointSupervisor& supervisor,
              const Guidance& guidance, const SimulationConfig& config) {
  if (result.status == MissionStatus::Diverged) {
    const std::string mechanism = guidance.loss_mechanism();
    if (!mechanism.empty()) result.reason += "; " + mechanism;
  }
  if (!finished) {
    if (supervisor.all_reached()) {
      result.status = MissionStatus::Completed;
      result.reason = "every waypoint reached";
    } else {
      const std::size_t i = supervisor.reached_count();
      result.status = MissionStatus::TimedOut;
      result.reason =
          describe_waypoint(config.waypoints, i, result.metrics.min_distance_to_waypoint_m[i]);
    }
  }
  if (result.status == MissionStatus::Completed || result.status == MissionStatus::TimedOut) {
    // A flight flown mostly by the fallback says nothing about the law: say so.
    const GuidanceHealth health = guidance.health();
    const double fraction = config.divergence.max_fallback_fraction;
    if (health.decisions > 0 &&
        static_cast<double>(health.fallbacks) > fraction * static_cast<double>(health.decisions)) {
      std::ostringstream msg;
      msg << "guidance '" << guidance.name() << "' fell back on " << health.fallbacks << " of "
          << health.decisions
          << " solver decisions (more than divergence.max_fallback_fraction = " << fraction
          << "); otherwise " << to_string(result.status) << ": " << result.reason;
      result.status = MissionStatus::Degraded;
      result.reason = msg.str();
    }
  }
}

}  // namespace

RunResult simulate(const SimulationConfig& config, Guidance& guidance, Disturbance& disturbance,
                   StepObserver* observer, MeasurementModel* measurement) {
  config.validate();
  const auto wall_start = std::chrono::steady_clock::now();

  const MultirotorPlant plant(config.vehicle);
  const CascadedInnerLoop inner_loop(config.controller_vehicle.value_or(config.vehicle),
                                     config.inner_loop);
  ReferenceFilter reference(config.reference);
  WaypointSupervisor supervisor(config.waypoints, config.supervisor);
  PerfectMeasurement perfect;
  MeasurementModel& sensor = measurement ? *measurement : perfect;

  const double T = config.step;
  const double horizon = config.end.horizon();
  const auto max_steps = static_cast<std::size_t>(std::llround(horizon / T));

  PlantState state = initial_plant_state(config);
  reference.reset(Eigen::Vector4d(config.initial_position.x(), config.initial_position.y(),
                                  config.initial_position.z(), config.initial_heading));
  supervisor.reset(config.initial_heading);
  disturbance.reset(config.seed, horizon);
  sensor.reset(config.seed);

  MetricsAccumulator metrics(config.waypoints);
  const std::vector<SignalInfo>& signal_info = guidance.signals();
  metrics.declare_signals(signal_info);
  const bool check_clearance = !config.environment.obstacles.empty();
  const double cos_max_tilt = std::cos(config.divergence.max_tilt);

  RunResult result;
  result.status = MissionStatus::TimedOut;
  GuidanceInput input;
  input.mission.waypoints = &supervisor.waypoints();
  input.mission.reference_filter = &reference;
  input.mission.supervisor = &supervisor;
  StepRecord record;
  double last_reach_time = 0.0;
  bool finished = false;
  std::size_t k = 0;

  const auto end_with = [&](MissionStatus status, std::string reason) {
    result.status = status;
    result.reason = std::move(reason);
    finished = true;
  };

  for (; k < max_steps && !finished; ++k) {
    const double t = static_cast<double>(k) * T;
    input.t = t;
    sensor.measure(t, state, input);
    supervisor.update(t, input.r_g, input.heading, reference.sample().eta[3]);
    input.reference = reference.sample();
    input.mission.active_index = supervisor.active_index();
    input.mission.active_target = supervisor.target();

    GuidanceCommand command;
    try {
      if (k == 0) guidance.reset(input);
      command = guidance.update(input);
    } catch (const SolverFailure& e) {
      end_with(MissionStatus::SolverFailed, e.what());
      break;
    }
    if (!command.position_g.allFinite() || !std::isfinite(command.heading)) {
      std::ostringstream msg;
      msg << "guidance '" << guidance.name() << "' produced a non-finite command at t = " << t
          << " s";
      end_with(MissionStatus::Diverged, msg.str());
      break;
    }

    const InnerLoopOutput inner = inner_loop.compute(state, command);
    bool saturated = false;
    for (bool s : inner.rotors.saturated) saturated = saturated || s;
    // The true heading; the ideal measurement has just computed it (the same atan2).
    const double heading =
        measurement ? std::atan2(-state.D_bg(1, 0), state.D_bg(0, 0)) : input.heading;
    metrics.add_step(t, state.r_g, heading, state.D_bg(2, 2), input.reference, command, saturated,
                     supervisor.reached_count() > 0, supervisor.active_index());
    if (check_clearance) metrics.add_clearance(config.environment.clearance(state.r_g));
    // The law's signals, read only where something uses them (a capped gain, an observer).
    SignalValues signals;
    if (metrics.watches_gains() || observer) signals = guidance.signal_values();
    if (metrics.watches_gains()) metrics.add_gains(signals, T);

    if (observer) {
      fill_record(record, t, state, command, input, inner.rotors, measurement != nullptr);
      record.signal_info = &signal_info;
      record.signals = signals;
      record.active_waypoint = supervisor.active_index();
      observer->on_step(record);
    }

    if (config.end.mode == EndCondition::Mode::AfterLastWaypoint && supervisor.all_reached()) {
      last_reach_time = supervisor.reach_times().back();
      if (t - last_reach_time >= config.end.hold_time) {
        end_with(MissionStatus::Completed, "every waypoint reached and held");
        ++k;
        break;
      }
    }

    plant.step(t, T, inner.rotors, disturbance, state);
    reference.step(supervisor.target(), T, supervisor.target_speed());

    const double t_next = static_cast<double>(k + 1) * T;
    if (const std::optional<Ending> ending = ending_after_step(
            config, state, reference.sample().eta.head<3>(), cos_max_tilt, check_clearance, t_next))
      end_with(ending->status, ending->reason);
  }

  const double flight_time = static_cast<double>(k) * T;
  result.metrics = metrics.finish(supervisor.reach_times(), guidance, flight_time);
  conclude(result, finished, supervisor, guidance, config);
  result.metrics.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace wayguide
