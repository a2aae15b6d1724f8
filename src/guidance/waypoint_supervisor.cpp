#include "wayguide/guidance/waypoint_supervisor.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace wayguide {

void SupervisorParams::validate() const { validate_fields(*this, "waypoints"); }

WaypointSupervisor::WaypointSupervisor(std::vector<Waypoint> waypoints,
                                       const SupervisorParams& params)
    : waypoints_(std::move(waypoints)), params_((params.validate(), params)) {
  if (waypoints_.empty()) throw std::invalid_argument("the waypoint list is empty");
  for (std::size_t i = 0; i < waypoints_.size(); ++i) {
    if (!waypoints_[i].position_g.allFinite() || !std::isfinite(waypoints_[i].heading)) {
      std::ostringstream msg;
      msg << "waypoint " << i << " is not finite";
      throw std::invalid_argument(msg.str());
    }
    const Waypoint& w = waypoints_[i];
    if (!(std::isnan(w.speed) || (std::isfinite(w.speed) && w.speed > 0.0)) ||
        !(std::isfinite(w.hold_time) && w.hold_time >= 0.0)) {
      std::ostringstream msg;
      msg << "waypoint " << i << ": speed must be > 0 (or unset) and hold_time >= 0, got "
          << w.speed << " m/s and " << w.hold_time << " s";
      throw std::invalid_argument(msg.str());
    }
  }
}

void WaypointSupervisor::reset(double reference_heading) {
  reach_times_.clear();
  holding_ = false;
  activate(0, reference_heading);
}

void WaypointSupervisor::activate(std::size_t index, double reference_heading) {
  active_ = index;
  const Waypoint& w = waypoints_[index];
  target_ << w.position_g, reference_heading + wrap_angle(w.heading - reference_heading);
}

bool WaypointSupervisor::within_acceptance(const Waypoint& w, const Vector3& r_g,
                                           double heading) const {
  return (r_g - w.position_g).norm() <= params_.acceptance_radius &&
         std::abs(wrap_angle(heading - w.heading)) <= params_.heading_tolerance;
}

bool WaypointSupervisor::update(double t, const Vector3& r_g, double heading,
                                double reference_heading) {
  if (holding_) {
    if (t < hold_until_) return false;
    holding_ = false;
    activate(active_ + 1, reference_heading);
    return true;
  }
  if (all_reached() || !within_acceptance(waypoints_[active_], r_g, heading)) return false;
  reach_times_.push_back(t);
  if (active_ + 1 < waypoints_.size()) {
    if (waypoints_[active_].hold_time > 0.0) {
      holding_ = true;
      hold_until_ = t + waypoints_[active_].hold_time;
      return false;
    }
    activate(active_ + 1, reference_heading);
    return true;
  }
  return false;
}

}  // namespace wayguide
