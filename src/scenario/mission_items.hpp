#pragma once
// The mission files' common part (src/scenario only): one mission item whatever the file format,
// and the two readings of a list of them (mission_items.cpp): the places for the planners and
// the mission as flown. The readers (mission_file.cpp) make the items; the writers and the
// geodesy are in mission_writers.cpp.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "wayguide/scenario/mission_file.hpp"

namespace wayguide::scenario::mission_detail {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kWgs84A = 6378137.0;                   // semi-major axis, m
inline constexpr double kWgs84F = 1.0 / 298.257223563;         // flattening
inline constexpr double kWgs84E2 = kWgs84F * (2.0 - kWgs84F);  // first eccentricity squared

inline constexpr int kNavWaypoint = 16;        // MAV_CMD_NAV_WAYPOINT
inline constexpr int kNavSplineWaypoint = 82;  // MAV_CMD_NAV_SPLINE_WAYPOINT

/// A navigation waypoint (plain or spline): what a place list keeps.
inline bool is_navigation_waypoint(int command) {
  return command == kNavWaypoint || command == kNavSplineWaypoint;
}

/// Earth-centred, earth-fixed coordinates of a geodetic point (WGS-84), m.
Vector3 to_ecef(const GeodeticPoint& g);

/// One mission item, whatever the file format.
struct RawItem {
  int command = 0;
  int frame = 0;
  /// MAVLink's seven parameters; NaN where the file has none (null). 4, 5, 6: lat, lon, alt.
  std::array<double, 7> p{};
  std::string where;  ///< for messages
  std::string name;
  int jump_id = -1;  ///< what a DO_JUMP names: QGC's doJumpId, WPL's index
  /// A complex item (survey, ...): its type, and how many stored items follow it (flagged
  /// `in_complex`); a place list leaves both out, a flown mission flies the stored items.
  std::string complex_type;
  std::size_t complex_children = 0;
  bool in_complex = false;
  bool altitude_from_terrain_field = false;  ///< a null altitude replaced by QGC's "Altitude"

  double yaw_deg() const { return p[3]; }
  double latitude() const { return p[4]; }
  double longitude() const { return p[5]; }
  double altitude() const { return p[6]; }
};

/// Both readings of one list of items: the places (navigation waypoints, for planning an order)
/// and the mission as flown in order. Neither empty is an error naming what was left out.
void interpret(GroundStationMission& out, const std::vector<RawItem>& items, double max_distance_m,
               std::size_t max_waypoints, MissionReading reading, const std::string& file);

}  // namespace wayguide::scenario::mission_detail
