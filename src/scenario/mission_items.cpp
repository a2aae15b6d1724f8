#include "mission_items.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include <fmt/format.h>

namespace wayguide::scenario {

using namespace mission_detail;

Vector3 mission_detail::to_ecef(const GeodeticPoint& g) {
  const double lat = g.latitude_deg * kPi / 180.0;
  const double lon = g.longitude_deg * kPi / 180.0;
  const double n = kWgs84A / std::sqrt(1.0 - kWgs84E2 * std::sin(lat) * std::sin(lat));
  return {(n + g.altitude_m) * std::cos(lat) * std::cos(lon),
          (n + g.altitude_m) * std::cos(lat) * std::sin(lon),
          (n * (1.0 - kWgs84E2) + g.altitude_m) * std::sin(lat)};
}

const char* mavlink_command_name(int command) {
  switch (command) {
    case 16:
      return "NAV_WAYPOINT";
    case 17:
      return "NAV_LOITER_UNLIM";
    case 18:
      return "NAV_LOITER_TURNS";
    case 19:
      return "NAV_LOITER_TIME";
    case 20:
      return "NAV_RETURN_TO_LAUNCH";
    case 21:
      return "NAV_LAND";
    case 22:
      return "NAV_TAKEOFF";
    case 31:
      return "NAV_LOITER_TO_ALT";
    case 82:
      return "NAV_SPLINE_WAYPOINT";
    case 84:
      return "NAV_VTOL_TAKEOFF";
    case 85:
      return "NAV_VTOL_LAND";
    case 93:
      return "NAV_DELAY";
    case 112:
      return "CONDITION_DELAY";
    case 115:
      return "CONDITION_YAW";
    case 177:
      return "DO_JUMP";
    case 178:
      return "DO_CHANGE_SPEED";
    case 183:
      return "DO_SET_SERVO";
    case 189:
      return "DO_LAND_START";
    case 201:
      return "DO_SET_ROI";
    case 203:
      return "DO_DIGICAM_CONTROL";
    case 205:
      return "DO_MOUNT_CONTROL";
    case 206:
      return "DO_SET_CAM_TRIGG_DIST";
    case 530:
      return "SET_CAMERA_MODE";
    case 2000:
      return "IMAGE_START_CAPTURE";
    case 2001:
      return "IMAGE_STOP_CAPTURE";
    case 2500:
      return "VIDEO_START_CAPTURE";
    case 2501:
      return "VIDEO_STOP_CAPTURE";
    case 3000:
      return "DO_VTOL_TRANSITION";
    default:
      return "unknown command";
  }
}

namespace {

enum class AltitudeReference { Absolute, RelativeToHome, Terrain };

/// The altitude reference of a MAV_FRAME; throws for frames that are not global.
AltitudeReference altitude_reference(int frame, const std::string& where) {
  switch (frame) {
    case 0:
    case 5:
      return AltitudeReference::Absolute;
    case 3:
    case 6:
      return AltitudeReference::RelativeToHome;
    case 10:
    case 11:
      return AltitudeReference::Terrain;
    default:
      break;
  }
  std::ostringstream msg;
  msg << where << ": coordinate frame " << frame
      << " is not a global one (0, 3, 5, 6, 10 or 11): only latitude/longitude waypoints load";
  throw MissionFileError(msg.str());
}

/// The ground-frame position of a point at `height` m above home: east and north are the exact
/// east-north-up components at home; up is the height itself, not ENU's up (which drops by
/// d²/2R, 7.8 m at 10 km, below a point at home's height).
Vector3 local_position(const GeodeticPoint& home, double latitude, double longitude,
                       double height) {
  const Vector3 enu = geodetic_to_enu(home, GeodeticPoint{latitude, longitude, home.altitude_m});
  return {enu.x(), enu.y(), height};
}

// Whether the item gives its own latitude and longitude (0/0 is ArduPilot's "here").
bool has_position(const RawItem& item) {
  return std::isfinite(item.latitude()) && std::isfinite(item.longitude()) &&
         !(item.latitude() == 0.0 && item.longitude() == 0.0);
}

void check_distance(const GroundStationMission& mission, const RawItem& item,
                    const Vector3& position, double max_distance_m) {
  // East and north at home wrap: a point beyond a quarter of the Earth comes back towards home
  // (the antipode has none at all). The straight chord between the two points through the Earth
  // cannot, and no great-circle distance is shorter than it. (An item flown "here" has no
  // position of its own: where the vehicle is was checked when it got there.)
  double chord = 0.0;
  if (has_position(item)) {
    const GeodeticPoint at_home_height{item.latitude(), item.longitude(), mission.home.altitude_m};
    chord = (to_ecef(at_home_height) - to_ecef(mission.home)).norm();
  }
  if (const double distance = std::max(position.norm(), chord); !(distance <= max_distance_m)) {
    std::ostringstream msg;
    msg.precision(10);
    msg << item.where << ": latitude " << item.latitude() << ", longitude " << item.longitude()
        << " lies " << std::llround(distance) << " m from home, more than the limit of "
        << max_distance_m << " m (limits.max_place_distance in the scenario)";
    if (item.latitude() == 0.0 && item.longitude() == 0.0)
      msg << "; 0/0 is ArduPilot's placeholder for a waypoint without a position";
    else if (mission.home.latitude_deg == 0.0 && mission.home.longitude_deg == 0.0)
      msg << "; the home position is 0/0, ArduPilot's placeholder for a home not yet known";
    throw MissionFileError(msg.str());
  }
}

void add_item(GroundStationMission& mission, const RawItem& item, double& heading,
              double max_distance_m) {
  if (!item.complex_type.empty()) {
    mission.warnings.push_back(item.where + ": item of type 'ComplexItem' (" + item.complex_type +
                               ") is not a simple waypoint; left out");
    return;
  }
  if (item.in_complex) return;
  if (!is_navigation_waypoint(item.command)) {
    std::ostringstream msg;
    msg << item.where << ": MAV_CMD " << item.command << " (" << mavlink_command_name(item.command)
        << ") is not a waypoint command; left out";
    mission.warnings.push_back(msg.str());
    return;
  }
  const double altitude =
      std::isfinite(item.altitude())
          ? item.altitude()
          : (mission.places.empty() ? 0.0 : mission.places.back().pose.position_g.z());
  if (!std::isfinite(item.latitude()) || std::abs(item.latitude()) > 90.0 ||
      !std::isfinite(item.longitude()) || std::abs(item.longitude()) > 180.0) {
    std::ostringstream msg;
    msg << item.where << ": latitude " << item.latitude() << ", longitude " << item.longitude()
        << " is not a position (latitude within ±90°, longitude within ±180°)";
    throw MissionFileError(msg.str());
  }
  if (!std::isfinite(item.altitude()))
    mission.warnings.push_back(item.where +
                               ": the altitude is null (a terrain-following item): the previous "
                               "place's height is taken");
  const AltitudeReference reference = altitude_reference(item.frame, item.where);
  if (reference == AltitudeReference::Terrain)
    mission.warnings.push_back(item.where +
                               ": terrain-relative altitude taken as relative to home "
                               "(no terrain model)");
  if (std::isfinite(item.yaw_deg()))
    heading = std::remainder(kPi / 2.0 - item.yaw_deg() * kPi / 180.0, 2.0 * kPi);
  Place place;
  place.name = item.name;
  place.pose.position_g = local_position(
      mission.home, item.latitude(), item.longitude(),
      reference == AltitudeReference::Absolute ? altitude - mission.home.altitude_m : altitude);
  check_distance(mission, item, place.pose.position_g, max_distance_m);
  place.pose.heading = heading;
  mission.places.push_back(place);
}

// ---- the mission as flown ----------------------------------------------------------------------

/// Notes that are said once for all the items they concern.
class Notes {
 public:
  void add(const std::string& what, const std::string& where) {
    auto it = std::find_if(notes_.begin(), notes_.end(),
                           [&what](const auto& n) { return n.first == what; });
    if (it == notes_.end()) notes_.emplace_back(what, std::vector<std::string>{where});
    else it->second.push_back(where);
  }
  void write_to(std::vector<std::string>& out) const {
    for (const auto& [what, wheres] : notes_) {
      std::string list;
      for (std::size_t i = 0; i < wheres.size() && i < 4; ++i) list += (i ? ", " : "") + wheres[i];
      if (wheres.size() > 4) list += fmt_count(wheres.size() - 4);
      out.push_back(list + ": " + what);
    }
  }

 private:
  static std::string fmt_count(std::size_t n) {
    return " and " + std::to_string(n) + " more item" + (n == 1 ? "" : "s");
  }
  std::vector<std::pair<std::string, std::vector<std::string>>> notes_;
};

// The item's position, or (for the 0/0 placeholder and an empty position) where the vehicle is
// (`here`); its height from its frame, or the current one when null.
Vector3 item_position(const GroundStationMission& mission, const RawItem& item, const Vector3& here,
                      bool here_when_empty, Notes& notes) {
  const AltitudeReference reference = altitude_reference(item.frame, item.where);
  if (reference == AltitudeReference::Terrain)
    notes.add("terrain-relative altitude flown as height above home (no terrain model)",
              item.where);
  if (item.altitude_from_terrain_field)
    notes.add("null altitude (terrain following): QGroundControl's \"Altitude\" taken", item.where);
  double height = here.z();
  if (std::isfinite(item.altitude()))
    height = reference == AltitudeReference::Absolute ? item.altitude() - mission.home.altitude_m
                                                      : item.altitude();
  else notes.add("null altitude: flown at the previous waypoint's height", item.where);
  if (!has_position(item)) {
    if (!here_when_empty && item.latitude() == 0.0 && item.longitude() == 0.0)
      notes.add(
          "latitude/longitude 0/0, ArduPilot's placeholder for 'here': flown from where "
          "the vehicle is",
          item.where);
    return Vector3(here.x(), here.y(), height);
  }
  if (std::abs(item.latitude()) > 90.0 || std::abs(item.longitude()) > 180.0) {
    std::ostringstream msg;
    msg << item.where << ": latitude " << item.latitude() << ", longitude " << item.longitude()
        << " is not a position (latitude within ±90°, longitude within ±180°)";
    throw MissionFileError(msg.str());
  }
  return local_position(mission.home, item.latitude(), item.longitude(), height);
}

// A QGroundControl complex item (a survey, a corridor scan): its stored items fly after it.
void note_complex_item(const RawItem& item, Notes& notes) {
  if (item.complex_children > 0)
    notes.add("complex item '" + item.complex_type + "': the " +
                  std::to_string(item.complex_children) +
                  " items QGroundControl stored for it are flown (cameras are not simulated)",
              item.where);
  else
    notes.add("complex item '" + item.complex_type +
                  "' without stored items (open and save the plan in QGroundControl to "
                  "store them): not flown",
              item.where);
}

// The index of the item a DO_JUMP goes to; throws when the mission has none of that number.
std::size_t jump_target(const std::vector<RawItem>& items, const RawItem& jump) {
  std::size_t target = items.size();
  for (std::size_t k = 0; k < items.size(); ++k)
    if (items[k].jump_id >= 0 && static_cast<double>(items[k].jump_id) == jump.p[0]) target = k;
  if (target == items.size())
    throw MissionFileError(jump.where + ": DO_JUMP to item " + std::to_string(jump.p[0]) +
                           ", which the mission does not have");
  return target;
}

void fly_items(GroundStationMission& mission, const std::vector<RawItem>& items,
               double max_distance_m, std::size_t max_waypoints) {
  Notes notes;
  Vector3 here = Vector3::Zero();  // home
  double heading = 0.0;
  double speed = mission.hover_speed;
  std::map<std::size_t, double> jumps_left;  // DO_JUMP item → repeats still to fly
  std::size_t executed = 0;
  const std::size_t max_executed = 16 * (max_waypoints + items.size());

  const auto push = [&](const RawItem& item, const Vector3& position, double hold) {
    if (mission.sequence.size() >= max_waypoints) {
      std::ostringstream msg;
      msg << item.where << ": the mission flies more than " << max_waypoints
          << " waypoints (limits.max_waypoints in the scenario)";
      throw MissionFileError(msg.str());
    }
    check_distance(mission, item, position, max_distance_m);
    Waypoint w;
    w.position_g = position;
    w.heading = heading;
    w.speed = speed;
    w.hold_time = hold;
    mission.sequence.push_back(w);
    here = position;
  };
  const auto position_of = [&](const RawItem& item, bool here_when_empty) {
    return item_position(mission, item, here, here_when_empty, notes);
  };
  const auto take_yaw = [&](const RawItem& item) {
    if (std::isfinite(item.yaw_deg()))
      heading = std::remainder(kPi / 2.0 - item.yaw_deg() * kPi / 180.0, 2.0 * kPi);
  };
  const auto hold_of = [&](const RawItem& item, double value) {
    if (std::isfinite(value) && value > 0.0) return value;
    if (std::isfinite(value) && value < 0.0) notes.add("negative hold time: no hold", item.where);
    return 0.0;
  };

  for (std::size_t pc = 0; pc < items.size(); ++pc) {
    if (++executed > max_executed)
      throw MissionFileError(items[pc].where + ": the mission's DO_JUMP loops run more than " +
                             std::to_string(max_executed) + " items");
    const RawItem& item = items[pc];
    if (!item.complex_type.empty()) {
      note_complex_item(item, notes);
      continue;
    }
    switch (item.command) {
      case kNavWaypoint:
      case kNavSplineWaypoint:
        take_yaw(item);
        push(item, position_of(item, false), hold_of(item, item.p[0]));
        break;
      case 19:  // NAV_LOITER_TIME: p1 s
        take_yaw(item);
        push(item, position_of(item, true), hold_of(item, item.p[0]));
        break;
      case 17:  // NAV_LOITER_UNLIM
      case 18:  // NAV_LOITER_TURNS
      case 31:  // NAV_LOITER_TO_ALT
        take_yaw(item);
        push(item, position_of(item, true), 0.0);
        notes.add(std::string("MAV_CMD ") + std::to_string(item.command) + " (" +
                      mavlink_command_name(item.command) +
                      ") flown as a waypoint at its position, without loitering",
                  item.where);
        break;
      case 22:  // NAV_TAKEOFF: up to its altitude, above its position or where the vehicle is
      case 84:
        take_yaw(item);
        push(item, position_of(item, true), 0.0);
        break;
      case 21:  // NAV_LAND: down to its altitude (0: home's height)
      case 85:
        take_yaw(item);
        push(item, position_of(item, true), 0.0);
        break;
      case 20: {  // NAV_RETURN_TO_LAUNCH: back above home at the current height, then down
        const Vector3 above_home(0.0, 0.0, here.z());
        push(item, above_home, 0.0);
        push(item, Vector3::Zero(), 0.0);
        break;
      }
      case 178:  // DO_CHANGE_SPEED: p2 m/s (−1, 0: no change)
        if (std::isfinite(item.p[1]) && item.p[1] > 0.0) speed = item.p[1];
        break;
      case 177: {  // DO_JUMP: p1 the item to jump to, p2 how many times
        const double repeat = item.p[1];
        if (!(std::isfinite(repeat) && repeat >= 0.0 && repeat <= 1e6))
          throw MissionFileError(item.where + ": DO_JUMP repeat count " + std::to_string(repeat) +
                                 " cannot be flown to an end (give 0 to 1000000 repeats)");
        const std::size_t target = jump_target(items, item);
        auto [left, inserted] = jumps_left.emplace(pc, repeat);
        if (left->second >= 1.0) {
          left->second -= 1.0;
          pc = target - 1;  // the loop's ++pc lands on the target
        } else {
          jumps_left.erase(left);  // a later pass through the loop counts afresh
        }
        (void)inserted;
        break;
      }
      default:
        notes.add(std::string("MAV_CMD ") + std::to_string(item.command) + " (" +
                      mavlink_command_name(item.command) + ") not flown",
                  item.where);
        break;
    }
  }
  notes.write_to(mission.sequence_warnings);
}

}  // namespace

void mission_detail::interpret(GroundStationMission& out, const std::vector<RawItem>& items,
                               double max_distance_m, std::size_t max_waypoints,
                               MissionReading reading, const std::string& file) {
  // Only the reading asked for can fail: an ArduPilot 0/0 waypoint is no place to plan through
  // but is flown from where the vehicle is, and a DO_JUMP that never ends does not matter to
  // the places.
  try {
    double heading = 0.0;
    for (const RawItem& item : items) add_item(out, item, heading, max_distance_m);
  } catch (const MissionFileError&) {
    if (reading == MissionReading::Places) throw;
    out.places.clear();
    out.warnings.clear();
  }
  try {
    fly_items(out, items, max_distance_m, max_waypoints);
  } catch (const MissionFileError&) {
    if (reading == MissionReading::Flight) throw;
    out.sequence.clear();
    out.sequence_warnings.clear();
  }
  if (reading == MissionReading::Places && out.places.empty())
    throw MissionFileError(describe_missing_waypoints(file, out.warnings));
  if (reading == MissionReading::Flight && out.sequence.empty())
    throw MissionFileError(describe_missing_waypoints(file, out.sequence_warnings));
}

std::string describe_missing_waypoints(const std::string& file,
                                       const std::vector<std::string>& warnings) {
  std::string msg = file + ": the mission has no waypoint (MAV_CMD_NAV_WAYPOINT) items";
  if (!warnings.empty()) {
    msg += "; left out:";
    for (const std::string& w : warnings) msg += "\n  " + w;
  }
  return msg;
}

Vector3 geodetic_to_enu(const GeodeticPoint& home, const GeodeticPoint& point) {
  const Vector3 d = to_ecef(point) - to_ecef(home);
  const double lat = home.latitude_deg * kPi / 180.0;
  const double lon = home.longitude_deg * kPi / 180.0;
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  return {-so * d.x() + co * d.y(), -sl * co * d.x() - sl * so * d.y() + cl * d.z(),
          cl * co * d.x() + cl * so * d.y() + sl * d.z()};
}

}  // namespace wayguide::scenario
