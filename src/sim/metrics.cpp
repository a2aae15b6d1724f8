#include "wayguide/sim/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "wayguide/math/rotation.hpp"

namespace wayguide {

MetricsAccumulator::MetricsAccumulator(const std::vector<Waypoint>& waypoints)
    : waypoints_(waypoints) {
  m_.waypoints_total = waypoints.size();
  m_.min_distance_to_waypoint_m.assign(waypoints.size(), std::numeric_limits<double>::infinity());
  m_.max_tracking_error_m = 0.0;
  m_.max_tracking_error_first_5s_m = 0.0;
}

void MetricsAccumulator::add_step(double t, const Vector3& r_g, double heading, double cos_tilt,
                                  const ReferenceSample& reference, const GuidanceCommand& command,
                                  bool rotor_saturated, bool after_first_waypoint,
                                  std::size_t active_waypoint) {
  const double e = (r_g - reference.eta.head<3>()).norm();
  sum_sq_ += e * e;
  m_.max_tracking_error_m = std::max(m_.max_tracking_error_m, e);
  if (t < 5.0) m_.max_tracking_error_first_5s_m = std::max(m_.max_tracking_error_first_5s_m, e);
  if (after_first_waypoint) {
    sum_sq_after_ += e * e;
    ++count_after_;
  }
  const double eh = wrap_angle(heading - reference.eta[3]);
  sum_sq_heading_ += eh * eh;

  const Eigen::Vector4d u(command.position_g.x(), command.position_g.y(), command.position_g.z(),
                          command.heading);
  if (have_previous_) {
    for (int i = 0; i < 4; ++i)
      m_.command_total_variation[static_cast<std::size_t>(i)] +=
          std::abs(u[i] - previous_command_[i]);
  }
  previous_command_ = u;
  have_previous_ = true;

  // The active waypoint and the one just reached: a flight passes its waypoints in turn, and
  // looking at all of them every step would cost O(waypoints) a step.
  const std::size_t first = active_waypoint > 0 ? active_waypoint - 1 : 0;
  for (std::size_t i = first; i <= active_waypoint && i < waypoints_.size(); ++i)
    m_.min_distance_to_waypoint_m[i] =
        std::min(m_.min_distance_to_waypoint_m[i], (r_g - waypoints_[i].position_g).norm());
  min_cos_tilt_ = std::min(min_cos_tilt_, cos_tilt);
  if (rotor_saturated) ++m_.rotor_saturation_steps;
  ++m_.steps;
}

void MetricsAccumulator::add_clearance(double clearance) {
  m_.min_clearance_m =
      std::isnan(m_.min_clearance_m) ? clearance : std::min(m_.min_clearance_m, clearance);
}

namespace {

// A gain sits at its ceiling when the clamp holds it there (to round-off).
bool at_ceiling(double gain, double ceiling) {
  return std::isfinite(ceiling) && gain >= ceiling - 1e-12 * std::max(1.0, std::abs(ceiling));
}

}  // namespace

void MetricsAccumulator::declare_signals(const std::vector<SignalInfo>& signals) {
  capped_gains_.clear();
  for (std::size_t i = 0; i < signals.size(); ++i)
    if (!signals[i].gain_family.empty() && std::isfinite(signals[i].cap))
      capped_gains_.emplace_back(i, signals[i].cap);
}

void MetricsAccumulator::add_gains(const SignalValues& values, double dt) {
  for (const auto& [i, cap] : capped_gains_) {
    if (i < values.size && at_ceiling(values.value[i], cap)) {
      m_.adaptive_gain_time_at_cap_s += dt;
      return;
    }
  }
}

RunMetrics MetricsAccumulator::finish(const std::vector<double>& reach_times,
                                      const Guidance& guidance, double flight_time) const {
  RunMetrics m = m_;
  const double n = static_cast<double>(std::max<std::size_t>(m.steps, 1));
  if (m.steps > 0) {
    m.rms_tracking_error_m = std::sqrt(sum_sq_ / n);
    m.rms_heading_error_rad = std::sqrt(sum_sq_heading_ / n);
  } else {
    m.max_tracking_error_m = std::numeric_limits<double>::quiet_NaN();
    m.max_tracking_error_first_5s_m = std::numeric_limits<double>::quiet_NaN();
  }
  if (count_after_ > 0)
    m.rms_tracking_error_after_first_waypoint_m =
        std::sqrt(sum_sq_after_ / static_cast<double>(count_after_));
  m.waypoint_reach_time_s = reach_times;
  m.waypoints_reached = reach_times.size();
  const std::vector<SignalInfo>& signals = guidance.signals();
  const SignalValues values = guidance.signal_values();
  for (std::size_t i = 0; i < signals.size() && i < values.size; ++i) {
    if (signals[i].gain_family.empty()) continue;
    m.adaptive_gain_final.push_back(values.value[i]);
    m.adaptive_gain = signals[i].gain_family;
    if (at_ceiling(values.value[i], signals[i].cap)) ++m.adaptive_gains_at_cap;
  }
  m.guidance_statistics = guidance.statistics();
  for (double& d : m.min_distance_to_waypoint_m)
    if (std::isinf(d)) d = std::numeric_limits<double>::quiet_NaN();  // never active
  m.flight_time_s = flight_time;
  m.max_tilt_rad = std::acos(std::clamp(min_cos_tilt_, -1.0, 1.0));
  return m;
}

}  // namespace wayguide
