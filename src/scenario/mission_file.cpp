#include "wayguide/scenario/mission_file.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "mission_items.hpp"
#include "wayguide/config/yaml_util.hpp"

namespace wayguide::scenario {

using namespace mission_detail;

namespace {
// A value as text for an error message, cut to a readable length.
// A list or an object is named, never dumped (dumping recurses, and the value may be large).
std::string shown(const nlohmann::json& value) {
  if (value.is_array()) return "a list of " + std::to_string(value.size()) + " values";
  if (value.is_object()) return "an object of " + std::to_string(value.size()) + " keys";
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 60) + "...";
  return text;
}

double json_number(const nlohmann::json& value, const std::string& where) {
  if (value.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!value.is_number())
    throw MissionFileError(where + ": expected a number, got " + shown(value));
  return value.get<double>();
}

// An integer field that fits an int; `fallback` when the key is absent and a fallback is given.
int json_integer(const nlohmann::json& object, const char* key, const std::string& where,
                 std::optional<int> fallback = std::nullopt) {
  if (!object.contains(key)) {
    if (fallback) return *fallback;
    throw MissionFileError(where + "." + key + ": expected an integer");
  }
  const nlohmann::json& v = object[key];
  const bool fits =
      (v.is_number_unsigned() &&
       v.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<int>::max())) ||
      (v.is_number_integer() && !v.is_number_unsigned() &&
       v.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
       v.get<std::int64_t>() <= std::numeric_limits<int>::max());
  if (!fits) {
    throw MissionFileError(where + "." + key + ": expected an integer of at most " +
                           std::to_string(std::numeric_limits<int>::max()) + " in size, got " +
                           shown(v));
  }
  return static_cast<int>(v.get<std::int64_t>());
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
    check_depth();
    return true;
  }
  bool end_object() {
    frames_.pop_back();
    return true;
  }
  bool start_array(std::size_t /*n*/) {
    value();
    frames_.emplace_back(false);
    check_depth();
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
  // A plan is a few levels deep (a survey's items inside a complex item: six); far deeper
  // nesting is refused where it starts, before anything walks it.
  void check_depth() {
    if (frames_.size() <= kMaxPlanDepth) return;
    frames_.erase(frames_.begin() + 8, frames_.end());  // the path shown: its first levels
    throw MissionFileError(file_ + ":" + std::to_string(current_line()) + ": " + path() +
                           "...: nested more than " + std::to_string(kMaxPlanDepth) +
                           " levels deep (a plan file is a few levels deep)");
  }
  static constexpr std::size_t kMaxPlanDepth = 64;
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
    raw.jump_id = json_integer(item, "doJumpId", where, -1);
    raw.name = "wp" + std::to_string(raw.jump_id >= 0 ? raw.jump_id : static_cast<int>(index) + 1);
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

GroundStationMission read_mission_file(const std::string& file, double max_distance_m,
                                       std::size_t max_waypoints, MissionReading reading) {
  std::string text;
  try {
    text = config::read_input_file(file);
  } catch (const config::ConfigError& e) {
    throw MissionFileError(e.what());
  }
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) throw MissionFileError(file + ": the mission file is empty");
  if (text.compare(first, 7, "QGC WPL") == 0)
    return parse_qgc_wpl(text.substr(first), file, max_distance_m, max_waypoints, reading);
  if (text[first] == '{') return parse_qgc_plan(text, file, max_distance_m, max_waypoints, reading);
  throw MissionFileError(file +
                         ": neither a QGroundControl .plan (JSON) nor a 'QGC WPL 110' mission");
}

}  // namespace wayguide::scenario
