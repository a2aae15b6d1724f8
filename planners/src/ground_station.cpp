#include "wayguide/planners/ground_station.hpp"

#include <cmath>
#include <cstddef>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

namespace wayguide::planners {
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

const char* command_name(int command) {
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
    case 82:
      return "NAV_SPLINE_WAYPOINT";
    case 178:
      return "DO_CHANGE_SPEED";
    case 206:
      return "DO_SET_CAM_TRIGG_DIST";
    default:
      return "command";
  }
}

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

/// One navigation item, whatever the file format.
struct RawItem {
  int command = 0;
  int frame = 0;
  double yaw_deg = std::numeric_limits<double>::quiet_NaN();
  double latitude = 0.0;
  double longitude = 0.0;
  double altitude = 0.0;
  std::string where;  ///< for messages
  std::string name;
};

void add_item(GroundStationMission& mission, const RawItem& item, double& heading,
              double max_distance_m) {
  if (item.command != kNavWaypoint && item.command != kNavSplineWaypoint) {
    std::ostringstream msg;
    msg << item.where << ": MAV_CMD " << item.command << " (" << command_name(item.command)
        << ") is not a waypoint command; left out";
    mission.warnings.push_back(msg.str());
    return;
  }
  if (!std::isfinite(item.latitude) || std::abs(item.latitude) > 90.0 ||
      !std::isfinite(item.longitude) || std::abs(item.longitude) > 180.0 ||
      !std::isfinite(item.altitude)) {
    std::ostringstream msg;
    msg << item.where << ": latitude " << item.latitude << ", longitude " << item.longitude
        << ", altitude " << item.altitude
        << " is not a position (latitude within ±90°, longitude within ±180°, finite altitude)";
    throw MissionFileError(msg.str());
  }
  const AltitudeReference reference = altitude_reference(item.frame, item.where);
  GeodeticPoint point{item.latitude, item.longitude, item.altitude};
  if (reference != AltitudeReference::Absolute) point.altitude_m += mission.home.altitude_m;
  if (reference == AltitudeReference::Terrain)
    mission.warnings.push_back(item.where +
                               ": terrain-relative altitude taken as relative to home "
                               "(no terrain model)");
  if (std::isfinite(item.yaw_deg))
    heading = std::remainder(kPi / 2.0 - item.yaw_deg * kPi / 180.0, 2.0 * kPi);
  Place place;
  place.name = item.name;
  place.pose.position_g = geodetic_to_enu(mission.home, point);
  if (const double distance = place.pose.position_g.norm(); !(distance <= max_distance_m)) {
    std::ostringstream msg;
    msg.precision(10);
    msg << item.where << ": latitude " << item.latitude << ", longitude " << item.longitude
        << " lies " << std::llround(distance) << " m from home, more than the limit of "
        << max_distance_m << " m (limits.max_place_distance in the scenario)";
    if (item.latitude == 0.0 && item.longitude == 0.0)
      msg << "; 0/0 is ArduPilot's placeholder for a waypoint without a position";
    else if (mission.home.latitude_deg == 0.0 && mission.home.longitude_deg == 0.0)
      msg << "; the home position is 0/0, ArduPilot's placeholder for a home not yet known";
    throw MissionFileError(msg.str());
  }
  place.pose.heading = heading;
  mission.places.push_back(place);
}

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
                                   double max_distance_m) {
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

  double heading = 0.0;
  const nlohmann::json& items = mission["items"];
  for (std::size_t i = 0; i < items.size(); ++i) {
    const nlohmann::json& item = items[i];
    const std::string where = file + ": mission.items[" + std::to_string(i) + "]";
    if (!item.is_object()) throw MissionFileError(where + ": expected an object");
    const std::string type = item.value("type", std::string());
    if (type != "SimpleItem") {
      out.warnings.push_back(where + ": item of type '" + type + "' (" +
                             item.value("complexItemType", std::string("?")) +
                             ") is not a simple waypoint; left out");
      continue;
    }
    RawItem raw;
    raw.where = where;
    raw.command = json_integer(item, "command", where);
    raw.frame = json_integer(item, "frame", where);
    raw.name = "wp" + std::to_string(item.value("doJumpId", static_cast<int>(i) + 1));
    if (raw.command == kNavWaypoint || raw.command == kNavSplineWaypoint) {
      if (!item.contains("params") || !item["params"].is_array() || item["params"].size() != 7)
        throw MissionFileError(where + ".params: expected 7 numbers");
      const nlohmann::json& p = item["params"];
      raw.yaw_deg = json_number(p[3], where + ".params[3]");
      raw.latitude = json_number(p[4], where + ".params[4]");
      raw.longitude = json_number(p[5], where + ".params[5]");
      raw.altitude = json_number(p[6], where + ".params[6]");
    }
    add_item(out, raw, heading, max_distance_m);
  }
  if (out.places.empty())
    throw MissionFileError(file + ": the mission has no waypoint (MAV_CMD_NAV_WAYPOINT) items");
  return out;
}

}  // namespace

GroundStationMission parse_qgc_plan(const std::string& text, const std::string& file,
                                    double max_distance_m) {
  // nlohmann_json throws its own exceptions for what the checks above do not catch (a number
  // past double's range, a key of the wrong type read with value(), text that is not UTF-8 in
  // an error message): each is a malformed file, reported as such (found by fuzz_mission).
  try {
    return read_qgc_plan(text, file, max_distance_m);
  } catch (const nlohmann::json::exception& e) {
    throw MissionFileError(file + ": malformed plan: " + e.what());
  }
}

GroundStationMission parse_qgc_wpl(const std::string& text, const std::string& file,
                                   double max_distance_m) {
  std::istringstream in(text);
  std::string line;
  std::size_t line_number = 0;
  if (!std::getline(in, line) || line.rfind("QGC WPL 110", 0) != 0)
    throw MissionFileError(file + ":1: expected the header 'QGC WPL 110'");
  ++line_number;
  GroundStationMission out;
  bool have_home = false;
  double heading = 0.0;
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
    raw.yaw_deg = v[7];
    raw.latitude = v[8];
    raw.longitude = v[9];
    raw.altitude = v[10];
    raw.name = "wp" + fields[0];
    add_item(out, raw, heading, max_distance_m);
  }
  if (!have_home) throw MissionFileError(file + ": the mission has no home item (item 0)");
  if (out.places.empty())
    throw MissionFileError(file + ": the mission has no waypoint (MAV_CMD_NAV_WAYPOINT) items");
  return out;
}

GroundStationMission read_mission_file(const std::string& file, double max_distance_m) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw MissionFileError(file + ": cannot open the mission file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) throw MissionFileError(file + ": the mission file is empty");
  if (text.compare(first, 7, "QGC WPL") == 0)
    return parse_qgc_wpl(text.substr(first), file, max_distance_m);
  if (text[first] == '{') return parse_qgc_plan(text, file, max_distance_m);
  throw MissionFileError(file +
                         ": neither a QGroundControl .plan (JSON) nor a 'QGC WPL 110' mission");
}

}  // namespace wayguide::planners
