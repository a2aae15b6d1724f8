#pragma once
/// @file
/// Waypoints and the supervisor that makes them active in turn (docs/model.md §4).

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <vector>

#include "wayguide/fields.hpp"
#include "wayguide/math/rotation.hpp"

namespace wayguide {

/// `w = (x, y, z, ψ)`: a position in ground coordinates (m) and a heading (rad), and what a
/// mission asks of it: the speed of the leg that leads to it and a hold once reached.
struct Waypoint {
  Vector3 position_g = Vector3::Zero();
  double heading = 0.0;
  /// Speed of the leg to this waypoint, m/s, for a limited reference (reference.max_speed caps
  /// it); NaN: reference.max_speed.
  double speed = std::numeric_limits<double>::quiet_NaN();
  double hold_time = 0.0;  ///< s to wait once reached before the next waypoint becomes active
};

struct SupervisorParams {
  double acceptance_radius = 0.10;  ///< m
  double heading_tolerance = 0.05;  ///< rad

  /// The fields, once (wayguide/fields.hpp): file keys, units, rules and meanings, from which
  /// validate(), the scenario reader and the table in docs/scenarios.md follow.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"acceptance_radius", "m",
             "a waypoint is reached with the vehicle within this distance", FieldRule::Positive},
            self.acceptance_radius);
    v.field({"heading_tolerance", "rad", "and with its heading within this of the waypoint's",
             FieldRule::Positive},
            self.heading_tolerance);
  }

  /// Throws std::invalid_argument naming the key (waypoints.acceptance_radius, ...).
  void validate() const;
};

class WaypointSupervisor {
 public:
  /// Throws std::invalid_argument on an empty list or a non-finite waypoint.
  WaypointSupervisor(std::vector<Waypoint> waypoints, const SupervisorParams& params);

  /// Starts at the first waypoint; `reference_heading` is η4 for the heading unwrapping.
  void reset(double reference_heading);

  /// Marks the active waypoint reached when the vehicle at `r_g` with heading `heading` is within
  /// the acceptance radius and the heading tolerance, and then activates the next one (after
  /// the waypoint's hold_time, when it has one). Returns true when the active waypoint changed.
  bool update(double t, const Vector3& r_g, double heading, double reference_heading);

  /// The active target for the reference filter, with the heading unwrapped to the nearest
  /// equivalent of η4 at activation.
  const Eigen::Vector4d& target() const { return target_; }
  /// Speed of the leg to the active waypoint, m/s (NaN: the reference's max_speed).
  double target_speed() const { return waypoints_[active_].speed; }
  std::size_t active_index() const { return active_; }
  std::size_t reached_count() const { return reach_times_.size(); }
  bool all_reached() const { return reach_times_.size() == waypoints_.size(); }
  const std::vector<double>& reach_times() const { return reach_times_; }
  const std::vector<Waypoint>& waypoints() const { return waypoints_; }
  const SupervisorParams& params() const { return params_; }

  /// True when (r_g, heading) would count as reaching `w`.
  bool within_acceptance(const Waypoint& w, const Vector3& r_g, double heading) const;

 private:
  void activate(std::size_t index, double reference_heading);

  std::vector<Waypoint> waypoints_;
  SupervisorParams params_;
  std::size_t active_ = 0;
  std::vector<double> reach_times_;
  bool holding_ = false;     ///< reached the active waypoint, waiting out its hold_time
  double hold_until_ = 0.0;  ///< s
  Eigen::Vector4d target_ = Eigen::Vector4d::Zero();
};

}  // namespace wayguide
