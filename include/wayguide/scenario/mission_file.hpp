#pragma once
/// @file
/// Missions from ground stations: QGroundControl `.plan` files (JSON) and `QGC WPL 110` text
/// missions, converted to places in local east-north-up metres about the home position.
///
/// East and north: geodetic (WGS-84 latitude, longitude) → ECEF → ENU at home, exact, no
/// flat-earth approximation. Up: the height above home, without the curvature drop of ENU's up
/// (d²/2R, 7.8 m at 10 km): a relative altitude (MAV_FRAME 3, 6) is that height as given, an
/// absolute one (0, 5) less the home altitude; a terrain-relative one (10, 11) is taken as
/// relative to home with a warning. Headings: MAVLink yaw is degrees clockwise from north, the
/// ground frame's ψ is counter-clockwise from east, so ψ = π/2 − yaw; an empty yaw (NaN, null)
/// keeps the previous heading. docs/missions.md says what is flown and what is refused.

#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "wayguide/guidance/place.hpp"
#include "wayguide/guidance/waypoint_supervisor.hpp"

namespace wayguide::scenario {

using wayguide::GeodeticPoint;
using wayguide::Place;

/// East-north-up coordinates (m) of `point` about `home` (x east, y north, z up).
Vector3 geodetic_to_enu(const GeodeticPoint& home, const GeodeticPoint& point);

/// A mission file read two ways: as places to visit in the best order (`places.mission_file`:
/// its navigation waypoints) and as the mission to fly in the file's order
/// (`waypoints.from_mission`: every item, docs/missions.md).
struct GroundStationMission {
  GeodeticPoint home;
  std::vector<Place> places;          ///< the navigation waypoints, in the file's order
  std::vector<std::string> warnings;  ///< items left out of `places` and why
  /// The mission as flown: every navigation item in order (takeoff, waypoints, loiters, land,
  /// return to launch as two waypoints; DO_JUMP loops unrolled; survey transects as stored),
  /// with the speed set by hoverSpeed and DO_CHANGE_SPEED (NaN: none given) and hold times.
  std::vector<Waypoint> sequence;
  /// What the flown mission leaves out or reads in its own way, one line per kind of item.
  std::vector<std::string> sequence_warnings;
  double hover_speed = std::numeric_limits<double>::quiet_NaN();  ///< QGC's hoverSpeed, m/s
};

/// Which reading of a mission file its caller needs: only that one's errors are thrown (an
/// ArduPilot 0/0 waypoint is no place to plan through, but is flown from where the vehicle is).
enum class MissionReading {
  Places,  ///< `places`: its navigation waypoints, to visit in the best order
  Flight,  ///< `sequence`: the mission as flown, in the file's order
};

/// "NAV_WAYPOINT", "DO_CHANGE_SPEED", ... for a MAV_CMD number ("unknown command" otherwise).
const char* mavlink_command_name(int command);

/// The message for a mission without navigation waypoints, listing what was left out.
std::string describe_missing_waypoints(const std::string& file,
                                       const std::vector<std::string>& warnings);

/// A mission file is malformed: the message names the file and the item or line.
class MissionFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The farthest a waypoint may lie from home unless the caller allows more, m (a scenario's
/// `limits.max_place_distance`). Farther is a MissionFileError naming the item: a mission that
/// spans a continent is a placeholder (ArduPilot's 0/0 latitude/longitude) or a typo, and
/// planning through it would split it into millions of waypoints.
constexpr double kDefaultMaxMissionDistance = 50000.0;

/// Parses a QGroundControl .plan (JSON: mission.items[], mission.plannedHomePosition). Its places
/// are the SimpleItems with MAV_CMD_NAV_WAYPOINT (16) or MAV_CMD_NAV_SPLINE_WAYPOINT (82), other
/// commands and complex items (surveys, ...) left out with a warning; its sequence is every item
/// as flown (GroundStationMission). A key given twice in one JSON object is a MissionFileError
/// with both lines; so is a reading (`reading`) without a waypoint, naming what was left out, and
/// a mission flying more than `max_waypoints`.
GroundStationMission parse_qgc_plan(const std::string& text, const std::string& file,
                                    double max_distance_m = kDefaultMaxMissionDistance,
                                    std::size_t max_waypoints = 100000,
                                    MissionReading reading = MissionReading::Places);

/// Parses a "QGC WPL 110" mission: tab-separated INDEX CURRENT FRAME COMMAND P1 P2 P3 P4 LAT LON
/// ALT AUTOCONTINUE; item 0 is the home position.
GroundStationMission parse_qgc_wpl(const std::string& text, const std::string& file,
                                   double max_distance_m = kDefaultMaxMissionDistance,
                                   std::size_t max_waypoints = 100000,
                                   MissionReading reading = MissionReading::Places);

/// Reads either format, told apart by content (a "QGC WPL" first line or a JSON object).
GroundStationMission read_mission_file(const std::string& file,
                                       double max_distance_m = kDefaultMaxMissionDistance,
                                       std::size_t max_waypoints = 100000,
                                       MissionReading reading = MissionReading::Places);

/// The inverse of the readers' conversion: the latitude and longitude whose east and north
/// about `home` are position's x and y, and the altitude home.altitude_m + position.z (the
/// height above home). Exact to well below a micrometre.
GeodeticPoint local_to_geodetic(const GeodeticPoint& home, const Vector3& position);

/// A QGroundControl .plan that flies `sequence` in order from `home`: one NAV_WAYPOINT a
/// waypoint (height above home, MAV_FRAME 3; yaw from the heading; hold time as param 1) and a
/// DO_CHANGE_SPEED where the leg speed changes; hoverSpeed is `hover_speed` (m/s). Reading it
/// back gives the same waypoints (to 1e-6 m).
std::string write_qgc_plan(const GeodeticPoint& home, const std::vector<Waypoint>& sequence,
                           double hover_speed = 5.0);

/// The same mission as "QGC WPL 110" text (item 0 the home position).
std::string write_qgc_wpl(const GeodeticPoint& home, const std::vector<Waypoint>& sequence);

}  // namespace wayguide::scenario
