#pragma once
/// @file
/// Per-run metrics, accumulated online so that campaigns need no time series.

#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "wayguide/control/inner_loop.hpp"
#include "wayguide/guidance/guidance.hpp"

namespace wayguide {

/// The metrics of metrics.json. NaN means "not defined for this run" and is written as null.
struct RunMetrics {
  std::size_t waypoints_total = 0;
  std::size_t waypoints_reached = 0;
  std::vector<double> waypoint_reach_time_s;
  /// The adaptive gains at the end, in the order the law declares them (SignalInfo with a
  /// gain_family): κ of (x–y, z, ψ), or super-twisting's α; empty for laws without them.
  std::vector<double> adaptive_gain_final;
  std::string adaptive_gain;  ///< their gain_family: "kappa", "alpha", or empty
  /// Adaptive gains that end at their ceiling: the adaptation wanted more.
  std::size_t adaptive_gains_at_cap = 0;
  double adaptive_gain_time_at_cap_s = 0.0;  ///< time with some gain at its ceiling, s
  double rms_tracking_error_m = std::numeric_limits<double>::quiet_NaN();
  double rms_tracking_error_after_first_waypoint_m = std::numeric_limits<double>::quiet_NaN();
  double max_tracking_error_m = std::numeric_limits<double>::quiet_NaN();
  double max_tracking_error_first_5s_m = std::numeric_limits<double>::quiet_NaN();
  double rms_heading_error_rad = std::numeric_limits<double>::quiet_NaN();
  std::array<double, 4> command_total_variation{};  ///< Σ|Δu| of (r̄1, r̄2, r̄3, ψ̄)
  /// Closest approach to each waypoint, m, while it was the active one or the one just reached
  /// (until the next is reached): a cost per step that does not grow with the mission. NaN
  /// (null) for a waypoint never made active.
  std::vector<double> min_distance_to_waypoint_m;
  double min_clearance_m = std::numeric_limits<double>::quiet_NaN();  ///< NaN without obstacles
  double max_tilt_rad = 0.0;
  std::size_t rotor_saturation_steps = 0;  ///< steps with at least one rotor clamped
  std::size_t steps = 0;
  double flight_time_s = 0.0;
  double wall_time_s = 0.0;
  std::vector<std::pair<std::string, double>> guidance_statistics;
};

/// Accumulates RunMetrics step by step.
class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(const std::vector<Waypoint>& waypoints);

  /// `cos_tilt` is D33, the cosine of the angle between z_b and z_g; `active_waypoint` is the
  /// supervisor's active index. Constant time, whatever the number of waypoints.
  void add_step(double t, const Vector3& r_g, double heading, double cos_tilt,
                const ReferenceSample& reference, const GuidanceCommand& command,
                bool rotor_saturated, bool after_first_waypoint, std::size_t active_waypoint);
  void add_clearance(double clearance);
  /// The law's signals (Guidance::signals()), once before the first add_gains(): which of them
  /// are adaptive gains with a ceiling.
  void declare_signals(const std::vector<SignalInfo>& signals);
  /// The guidance's adaptive gains over one step of `dt` s: `values` in the declared order.
  void add_gains(const SignalValues& values, double dt);
  /// Whether the law declared an adaptive gain with a ceiling (else add_gains() has nothing to do).
  bool watches_gains() const { return !capped_gains_.empty(); }

  /// Completes the metrics: reach times, κ, guidance statistics.
  RunMetrics finish(const std::vector<double>& reach_times, const Guidance& guidance,
                    double flight_time) const;

 private:
  const std::vector<Waypoint>& waypoints_;
  RunMetrics m_;
  double sum_sq_ = 0.0;
  double sum_sq_after_ = 0.0;
  std::size_t count_after_ = 0;
  double sum_sq_heading_ = 0.0;
  double min_cos_tilt_ = 1.0;
  bool have_previous_ = false;
  std::vector<std::pair<std::size_t, double>> capped_gains_;  ///< (signal index, ceiling)
  Eigen::Vector4d previous_command_ = Eigen::Vector4d::Zero();
};

}  // namespace wayguide
