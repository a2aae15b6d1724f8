#include "wayguide/scenario/mission_file.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace wayguide::scenario {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kWgs84A = 6378137.0;                   // semi-major axis, m
constexpr double kWgs84F = 1.0 / 298.257223563;         // flattening
constexpr double kWgs84E2 = kWgs84F * (2.0 - kWgs84F);  // first eccentricity squared

constexpr int kNavWaypoint = 16;
constexpr int kNavSplineWaypoint = 82;

Vector3 to_ecef(const GeodeticPoint& g) {
  const double lat = g.latitude_deg * kPi / 180.0;
  const double lon = g.longitude_deg * kPi / 180.0;
  const double n = kWgs84A / std::sqrt(1.0 - kWgs84E2 * std::sin(lat) * std::sin(lat));
  return {(n + g.altitude_m) * std::cos(lat) * std::cos(lon),
          (n + g.altitude_m) * std::cos(lat) * std::sin(lon),
          (n * (1.0 - kWgs84E2) + g.altitude_m) * std::sin(lat)};
}

}  // namespace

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

bool is_navigation_waypoint(int command) {
  return command == kNavWaypoint || command == kNavSplineWaypoint;
}

void check_distance(const GroundStationMission& mission, const RawItem& item,
                    const Vector3& position, double max_distance_m) {
  if (const double distance = position.norm(); !(distance <= max_distance_m)) {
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

bool has_position(const RawItem& item) {
  return std::isfinite(item.latitude()) && std::isfinite(item.longitude()) &&
         !(item.latitude() == 0.0 && item.longitude() == 0.0);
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
  // The item's position, or (for the 0/0 placeholder and an empty position) where the vehicle
  // is; its height from its frame, or the current one when null.
  const auto position_of = [&](const RawItem& item, bool here_when_empty) {
    const AltitudeReference reference = altitude_reference(item.frame, item.where);
    if (reference == AltitudeReference::Terrain)
      notes.add("terrain-relative altitude flown as height above home (no terrain model)",
                item.where);
    if (item.altitude_from_terrain_field)
      notes.add("null altitude (terrain following): QGroundControl's \"Altitude\" taken",
                item.where);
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
        std::size_t target = items.size();
        for (std::size_t k = 0; k < items.size(); ++k)
          if (items[k].jump_id >= 0 && static_cast<double>(items[k].jump_id) == item.p[0])
            target = k;
        if (target == items.size())
          throw MissionFileError(item.where + ": DO_JUMP to item " + std::to_string(item.p[0]) +
                                 ", which the mission does not have");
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

// Both readings of one list of items: the places (navigation waypoints, for planning an order)
// and the mission as flown in order. Neither empty is an error naming what was left out.
void interpret(GroundStationMission& out, const std::vector<RawItem>& items, double max_distance_m,
               std::size_t max_waypoints, MissionReading reading, const std::string& file) {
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

}  // namespace

std::string describe_missing_waypoints(const std::string& file,
                                       const std::vector<std::string>& warnings) {
  std::string msg = file + ": the mission has no waypoint (MAV_CMD_NAV_WAYPOINT) items";
  if (!warnings.empty()) {
    msg += "; left out:";
    for (const std::string& w : warnings) msg += "\n  " + w;
  }
  return msg;
}

namespace {
double json_number(const nlohmann::json& value, const std::string& where) {
  if (value.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!value.is_number())
    throw MissionFileError(where + ": expected a number, got " + value.dump());
  return value.get<double>();
}

int json_integer(const nlohmann::json& object, const char* key, const std::string& where) {
  if (!object.contains(key) || !object[key].is_number_integer())
    throw MissionFileError(where + "." + key + ": expected an integer");
  return object[key].get<int>();
}

double parse_field(const std::string& text, const std::string& where) {
  try {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    if (used != text.size()) throw std::invalid_argument(text);
    return value;
  } catch (const std::exception&) {
    throw MissionFileError(where + ": '" + text + "' is not a number");
  }
}

}  // namespace

Vector3 geodetic_to_enu(const GeodeticPoint& home, const GeodeticPoint& point) {
  const Vector3 d = to_ecef(point) - to_ecef(home);
  const double lat = home.latitude_deg * kPi / 180.0;
  const double lon = home.longitude_deg * kPi / 180.0;
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  return {-so * d.x() + co * d.y(), -sl * co * d.x() - sl * so * d.y() + cl * d.z(),
          cl * co * d.x() + cl * so * d.y() + sl * d.z()};
}

namespace {

// ---- duplicate keys ------------------------------------------------------------------------
// nlohmann_json keeps the last of two equal keys without a word; a plan file is read once more
// through the SAX interface to reject them, with both lines. The SAX events carry no position,
// so the text is fed through an iterator that remembers how far the parser has read: when a key
// arrives, the lexer stands on its closing quote.

class TrackingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  TrackingIterator(const char* p, const char** read_up_to) : p_(p), read_up_to_(read_up_to) {}
  reference operator*() const { return *p_; }
  TrackingIterator& operator++() {
    ++p_;
    *read_up_to_ = p_;
    return *this;
  }
  TrackingIterator operator++(int) {
    TrackingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const TrackingIterator& other) const { return p_ == other.p_; }
  bool operator!=(const TrackingIterator& other) const { return p_ != other.p_; }

 private:
  const char* p_;
  const char** read_up_to_;
};

class DuplicateKeySax {
 public:
  using json = nlohmann::json;
  DuplicateKeySax(const std::string& text, std::string file, const char** read_up_to)
      : text_(text), file_(std::move(file)), read_up_to_(read_up_to), counted_(text.data()) {}

  bool null() { return value(); }
  bool boolean(bool /*v*/) { return value(); }
  bool number_integer(json::number_integer_t /*v*/) { return value(); }
  bool number_unsigned(json::number_unsigned_t /*v*/) { return value(); }
  bool number_float(json::number_float_t /*v*/, const json::string_t& /*text*/) { return value(); }
  bool string(json::string_t& /*v*/) { return value(); }
  bool binary(json::binary_t& /*v*/) { return value(); }
  bool start_object(std::size_t /*n*/) {
    value();
    frames_.emplace_back(true);
    return true;
  }
  bool end_object() {
    frames_.pop_back();
    return true;
  }
  bool start_array(std::size_t /*n*/) {
    value();
    frames_.emplace_back(false);
    return true;
  }
  bool end_array() {
    frames_.pop_back();
    return true;
  }
  bool key(json::string_t& k) {
    Frame& f = frames_.back();
    f.key = k;
    const std::size_t line = current_line();
    const auto [it, inserted] = f.seen.emplace(k, line);
    if (!inserted)
      throw MissionFileError(file_ + ":" + std::to_string(line) + ": " + path() +
                             ": duplicate key (first at line " + std::to_string(it->second) +
                             "); a key may appear only once in an object");
    return true;
  }
  bool parse_error(std::size_t /*position*/, const std::string& /*token*/,
                   const nlohmann::detail::exception& /*e*/) {
    return false;  // the DOM parse has reported syntax errors already
  }

 private:
  struct Frame {
    explicit Frame(bool object) : is_object(object) {}
    bool is_object = false;
    std::string key;
    std::size_t index = 0;
    std::map<std::string, std::size_t> seen;  // key -> its line
  };

  bool value() {
    if (!frames_.empty() && !frames_.back().is_object) ++frames_.back().index;
    return true;
  }
  std::string path() const {
    std::string out;
    for (const Frame& f : frames_) {
      if (f.is_object) out += (out.empty() ? "" : ".") + f.key;
      else out += "[" + std::to_string(f.index == 0 ? 0 : f.index - 1) + "]";
    }
    return out.empty() ? "<top>" : out;
  }
  // Lines are counted once over the text as the parser moves on, not from the start each time.
  std::size_t current_line() {
    for (; counted_ < *read_up_to_ && counted_ < text_.data() + text_.size(); ++counted_)
      if (*counted_ == '\n') ++line_;
    return line_;
  }

  const std::string& text_;
  std::string file_;
  const char** read_up_to_;
  const char* counted_;
  std::size_t line_ = 1;
  std::vector<Frame> frames_;
};

void reject_duplicate_keys(const std::string& text, const std::string& file) {
  const char* read_up_to = text.data();
  DuplicateKeySax sax(text, file, &read_up_to);
  nlohmann::json::sax_parse(TrackingIterator(text.data(), &read_up_to),
                            TrackingIterator(text.data() + text.size(), &read_up_to), &sax);
}

GroundStationMission read_qgc_plan(const std::string& text, const std::string& file,
                                   double max_distance_m, std::size_t max_waypoints,
                                   MissionReading reading) {
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw MissionFileError(file + ": not valid JSON: " + e.what());
  }
  reject_duplicate_keys(text, file);
  if (!root.is_object() || root.value("fileType", std::string()) != "Plan")
    throw MissionFileError(file + ": not a QGroundControl plan (\"fileType\": \"Plan\" missing)");
  if (!root.contains("mission") || !root["mission"].is_object())
    throw MissionFileError(file + ": the plan has no \"mission\" object");
  const nlohmann::json& mission = root["mission"];
  const std::string where_home = file + ": mission.plannedHomePosition";
  if (!mission.contains("plannedHomePosition") || !mission["plannedHomePosition"].is_array() ||
      mission["plannedHomePosition"].size() != 3)
    throw MissionFileError(where_home + ": expected [latitude, longitude, altitude]");
  GroundStationMission out;
  const nlohmann::json& home = mission["plannedHomePosition"];
  out.home = {json_number(home[0], where_home + "[0]"), json_number(home[1], where_home + "[1]"),
              json_number(home[2], where_home + "[2]")};
  if (!std::isfinite(out.home.latitude_deg) || !std::isfinite(out.home.longitude_deg) ||
      !std::isfinite(out.home.altitude_m) || std::abs(out.home.latitude_deg) > 90.0 ||
      std::abs(out.home.longitude_deg) > 180.0)
    throw MissionFileError(where_home + ": not a position");
  if (!mission.contains("items") || !mission["items"].is_array())
    throw MissionFileError(file + ": mission.items: expected a list");

  if (mission.contains("hoverSpeed") && mission["hoverSpeed"].is_number()) {
    const double hover = mission["hoverSpeed"].get<double>();
    if (std::isfinite(hover) && hover > 0.0) out.hover_speed = hover;
  }
  std::vector<RawItem> raw_items;
  const auto read_simple = [&](const nlohmann::json& item, const std::string& where,
                               std::size_t index) {
    RawItem raw;
    raw.where = where;
    raw.command = json_integer(item, "command", where);
    raw.frame = json_integer(item, "frame", where);
    raw.jump_id = item.value("doJumpId", -1);
    raw.name = "wp" + std::to_string(item.value("doJumpId", static_cast<int>(index) + 1));
    raw.p.fill(std::numeric_limits<double>::quiet_NaN());
    const bool has_params =
        item.contains("params") && item["params"].is_array() && item["params"].size() == 7;
    if (is_navigation_waypoint(raw.command) && !has_params)
      throw MissionFileError(where + ".params: expected 7 numbers");
    if (has_params) {
      const nlohmann::json& p = item["params"];
      for (std::size_t k = 0; k < 7; ++k)
        raw.p[k] = json_number(p[k], where + ".params[" + std::to_string(k) + "]");
    }
    // A terrain-following item leaves its altitude to QGroundControl's upload (null here); its
    // height above the ground is in "Altitude".
    if (std::isnan(raw.p[6]) && item.contains("Altitude") && item["Altitude"].is_number()) {
      raw.p[6] = item["Altitude"].get<double>();
      raw.frame = 3;
      raw.altitude_from_terrain_field = true;
    }
    return raw;
  };
  const nlohmann::json& items = mission["items"];
  for (std::size_t i = 0; i < items.size(); ++i) {
    const nlohmann::json& item = items[i];
    const std::string where = file + ": mission.items[" + std::to_string(i) + "]";
    if (!item.is_object()) throw MissionFileError(where + ": expected an object");
    const std::string type = item.value("type", std::string());
    if (type == "SimpleItem") {
      raw_items.push_back(read_simple(item, where, i));
      continue;
    }
    RawItem complex;
    complex.where = where;
    complex.complex_type = item.value("complexItemType", std::string("?"));
    if (type != "ComplexItem") complex.complex_type = "type '" + type + "'";
    // Surveys and corridor scans store the items they fly (transects, camera triggers).
    std::vector<RawItem> children;
    if (item.contains("TransectStyleComplexItem") && item["TransectStyleComplexItem"].is_object()) {
      const nlohmann::json& t = item["TransectStyleComplexItem"];
      if (t.contains("Items") && t["Items"].is_array()) {
        for (std::size_t k = 0; k < t["Items"].size(); ++k) {
          const std::string inner =
              where + ".TransectStyleComplexItem.Items[" + std::to_string(k) + "]";
          const nlohmann::json& child = t["Items"][k];
          if (!child.is_object() || child.value("type", std::string()) != "SimpleItem")
            throw MissionFileError(inner + ": expected a SimpleItem");
          RawItem r = read_simple(child, inner, k);
          r.in_complex = true;
          r.jump_id = -1;
          children.push_back(std::move(r));
        }
      }
    }
    complex.complex_children = children.size();
    raw_items.push_back(complex);
    for (RawItem& r : children) raw_items.push_back(std::move(r));
  }
  interpret(out, raw_items, max_distance_m, max_waypoints, reading, file);
  return out;
}

}  // namespace

GroundStationMission parse_qgc_plan(const std::string& text, const std::string& file,
                                    double max_distance_m, std::size_t max_waypoints,
                                    MissionReading reading) {
  // nlohmann_json throws its own exceptions for what the checks above do not catch (a number
  // past double's range, a key of the wrong type read with value(), text that is not UTF-8 in
  // an error message): each is a malformed file, reported as such (found by fuzz_mission).
  try {
    return read_qgc_plan(text, file, max_distance_m, max_waypoints, reading);
  } catch (const nlohmann::json::exception& e) {
    throw MissionFileError(file + ": malformed plan: " + e.what());
  }
}

GroundStationMission parse_qgc_wpl(const std::string& text, const std::string& file,
                                   double max_distance_m, std::size_t max_waypoints,
                                   MissionReading reading) {
  std::istringstream in(text);
  std::string line;
  std::size_t line_number = 0;
  if (!std::getline(in, line) || line.rfind("QGC WPL 110", 0) != 0)
    throw MissionFileError(file + ":1: expected the header 'QGC WPL 110'");
  ++line_number;
  GroundStationMission out;
  bool have_home = false;
  std::vector<RawItem> raw_items;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::string where = file + ":" + std::to_string(line_number);
    std::vector<std::string> fields;
    std::istringstream split(line);
    for (std::string field; split >> field;) fields.push_back(field);
    if (fields.size() != 12) {
      std::ostringstream msg;
      msg << where << ": expected 12 fields (INDEX CURRENT FRAME COMMAND P1 P2 P3 P4 LAT LON ALT "
          << "AUTOCONTINUE), got " << fields.size();
      throw MissionFileError(msg.str());
    }
    std::vector<double> v;
    for (std::size_t k = 0; k < fields.size(); ++k)
      v.push_back(parse_field(fields[k], where + " field " + std::to_string(k + 1)));
    if (!have_home) {
      // Item 0 is the home position, always in absolute altitude.
      out.home = {v[8], v[9], v[10]};
      if (std::abs(v[8]) > 90.0 || std::abs(v[9]) > 180.0 || !std::isfinite(v[10]))
        throw MissionFileError(where + ": the home position (item 0) is not a position");
      have_home = true;
      continue;
    }
    // Frame and command are small integer codes; anything else would overflow the cast.
    for (const int field : {2, 3})
      if (!(std::abs(v[field]) <= 1e6) || v[field] != std::floor(v[field]))
        throw MissionFileError(where + ": field " + std::to_string(field + 1) +
                               " (frame or command) must be an integer code");
    RawItem raw;
    raw.where = where;
    raw.frame = static_cast<int>(v[2]);
    raw.command = static_cast<int>(v[3]);
    for (std::size_t k = 0; k < 7; ++k) raw.p[k] = v[4 + k];
    raw.name = "wp" + fields[0];
    if (std::abs(v[0]) <= 1e6 && v[0] == std::floor(v[0])) raw.jump_id = static_cast<int>(v[0]);
    raw_items.push_back(raw);
  }
  if (!have_home) throw MissionFileError(file + ": the mission has no home item (item 0)");
  interpret(out, raw_items, max_distance_m, max_waypoints, reading, file);
  return out;
}

namespace {

GeodeticPoint from_ecef(const Vector3& e) {
  // Bowring's iteration; ten rounds reach double precision for any height a mission has.
  const double p = std::hypot(e.x(), e.y());
  const double lon = std::atan2(e.y(), e.x());
  double lat = std::atan2(e.z(), p * (1.0 - kWgs84E2));
  double h = 0.0;
  for (int k = 0; k < 10; ++k) {
    const double n = kWgs84A / std::sqrt(1.0 - kWgs84E2 * std::sin(lat) * std::sin(lat));
    h = p / std::cos(lat) - n;
    lat = std::atan2(e.z(), p * (1.0 - kWgs84E2 * n / (n + h)));
  }
  return {lat * 180.0 / kPi, lon * 180.0 / kPi, h};
}

double yaw_degrees(double heading) {
  double yaw = 90.0 - heading * 180.0 / kPi;
  yaw = std::fmod(yaw, 360.0);
  return yaw < 0.0 ? yaw + 360.0 : yaw;
}

}  // namespace

GeodeticPoint local_to_geodetic(const GeodeticPoint& home, const Vector3& position) {
  const double lat = home.latitude_deg * kPi / 180.0;
  const double lon = home.longitude_deg * kPi / 180.0;
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  const Vector3 origin = to_ecef(home);
  // ENU → ECEF; the up component u is found so that the point lies at home's height.
  const auto ecef_of = [&](double u) {
    const double x = position.x(), y = position.y();
    return Vector3(origin.x() - so * x - sl * co * y + cl * co * u,
                   origin.y() + co * x - sl * so * y + cl * so * u, origin.z() + cl * y + sl * u);
  };
  double u = 0.0;
  GeodeticPoint g;
  for (int k = 0; k < 8; ++k) {
    g = from_ecef(ecef_of(u));
    u -= g.altitude_m - home.altitude_m;
  }
  g = from_ecef(ecef_of(u));
  g.altitude_m = home.altitude_m + position.z();
  return g;
}

std::string write_qgc_plan(const GeodeticPoint& home, const std::vector<Waypoint>& sequence,
                           double hover_speed) {
  nlohmann::json items = nlohmann::json::array();
  double speed = hover_speed;
  int id = 1;
  for (const Waypoint& w : sequence) {
    if (std::isfinite(w.speed) && w.speed != speed) {
      speed = w.speed;
      items.push_back({{"type", "SimpleItem"},
                       {"command", 178},
                       {"frame", 2},
                       {"doJumpId", id++},
                       {"autoContinue", true},
                       {"params", {1, speed, -1, 0, 0, 0, 0}}});
    }
    const GeodeticPoint g = local_to_geodetic(home, w.position_g);
    const double z = w.position_g.z();
    items.push_back(
        {{"type", "SimpleItem"},
         {"command", kNavWaypoint},
         {"frame", 3},
         {"doJumpId", id++},
         {"autoContinue", true},
         {"AltitudeMode", 1},
         {"Altitude", z},
         {"AMSLAltAboveTerrain", nullptr},
         {"params",
          {w.hold_time, 0, 0, yaw_degrees(w.heading), g.latitude_deg, g.longitude_deg, z}}});
  }
  nlohmann::json plan = {
      {"fileType", "Plan"},
      {"version", 1},
      {"groundStation", "wayguide"},
      {"geoFence",
       {{"circles", nlohmann::json::array()},
        {"polygons", nlohmann::json::array()},
        {"version", 2}}},
      {"rallyPoints", {{"points", nlohmann::json::array()}, {"version", 2}}},
      {"mission",
       {{"version", 2},
        {"firmwareType", 12},
        {"vehicleType", 2},
        {"cruiseSpeed", 15},
        {"hoverSpeed", hover_speed},
        {"plannedHomePosition", {home.latitude_deg, home.longitude_deg, home.altitude_m}},
        {"items", items}}}};
  return plan.dump(4) + "\n";
}

std::string write_qgc_wpl(const GeodeticPoint& home, const std::vector<Waypoint>& sequence) {
  std::string out = "QGC WPL 110\n";
  out += fmt::format("0\t1\t0\t16\t0\t0\t0\t0\t{}\t{}\t{}\t1\n", home.latitude_deg,
                     home.longitude_deg, home.altitude_m);
  std::size_t index = 1;
  double speed = std::numeric_limits<double>::quiet_NaN();
  for (const Waypoint& w : sequence) {
    if (std::isfinite(w.speed) && !(w.speed == speed)) {
      speed = w.speed;
      out += fmt::format("{}\t0\t2\t178\t1\t{}\t-1\t0\t0\t0\t0\t1\n", index++, speed);
    }
    const GeodeticPoint g = local_to_geodetic(home, w.position_g);
    out += fmt::format("{}\t0\t3\t16\t{}\t0\t0\t{}\t{}\t{}\t{}\t1\n", index++, w.hold_time,
                       yaw_degrees(w.heading), g.latitude_deg, g.longitude_deg, w.position_g.z());
  }
  return out;
}

GroundStationMission read_mission_file(const std::string& file, double max_distance_m,
                                       std::size_t max_waypoints, MissionReading reading) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw MissionFileError(file + ": cannot open the mission file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) throw MissionFileError(file + ": the mission file is empty");
  if (text.compare(first, 7, "QGC WPL") == 0)
    return parse_qgc_wpl(text.substr(first), file, max_distance_m, max_waypoints, reading);
  if (text[first] == '{') return parse_qgc_plan(text, file, max_distance_m, max_waypoints, reading);
  throw MissionFileError(file +
                         ": neither a QGroundControl .plan (JSON) nor a 'QGC WPL 110' mission");
}

}  // namespace wayguide::scenario
