// Column mappings of delimited logs: the presets of the known formats, a mapping file, and
// `key=value` overrides (docs/identification.md, "Logs").
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "delimited_text.hpp"
#include "wayguide/estimators/log_formats.hpp"
#include "wayguide/estimators/log_readers.hpp"

namespace wayguide::estimators {

using detail::kAxis;
using detail::parse_field;
using detail::trim;

void ColumnMapping::validate() const {
  if (time.empty()) throw std::invalid_argument("mapping: 'time' must name a column");
  for (int i = 0; i < 3; ++i) {
    if (position[i].empty()) {
      throw std::invalid_argument(std::string("mapping: 'position' ") + kAxis[i] +
                                  " must name a column");
    }
    if (setpoint[i].empty()) {
      throw std::invalid_argument(std::string("mapping: 'setpoint' ") + kAxis[i] +
                                  " must name a column");
    }
  }
  if (!(time_scale > 0.0) || !std::isfinite(time_scale)) {
    throw std::invalid_argument("mapping: time_scale must be > 0, got " +
                                std::to_string(time_scale));
  }
  if (!(length_scale > 0.0) || !std::isfinite(length_scale)) {
    throw std::invalid_argument("mapping: length_scale must be > 0, got " +
                                std::to_string(length_scale));
  }
  if (bracket_prefix_fields < 0) {
    throw std::invalid_argument("mapping: bracket_prefix_fields must be >= 0, got " +
                                std::to_string(bracket_prefix_fields));
  }
}

ColumnMapping mapping_preset(const std::string& name) {
  ColumnMapping m;
  if (name == kDefaultLogFormat) {
    // timeseries.csv of `wayguide run` (src/app/results.cpp, docs/files.md); the names of older
    // files (cmd_x[m], ...) are read too, units in brackets ignored. The heading is the third
    // 1-2-3 angle and its rate is derived (ψ̇ ≠ ω_z at a tilt).
    m.ignore_units_in_names = true;
    m.time = "t";
    for (int i = 0; i < 3; ++i) {
      const std::string a = kAxis[i];
      m.position[i] = "r_" + a;
      m.velocity[i] = "v_" + a;
      m.setpoint[i] = "command_" + a + "|cmd_" + a;
    }
    m.heading = "alpha3";
    m.setpoint_heading = "command_psi|cmd_psi";
    return m;
  }
  if (name == kWayguideMeasuredPreset) {
    // timeseries.csv of a flight with a measurement model: what the guidance saw (measured_*),
    // noise and delay included, as a real log holds it; the setpoint is the command as before.
    m = mapping_preset(kDefaultLogFormat);
    for (int i = 0; i < 3; ++i) {
      const std::string a = kAxis[i];
      m.position[i] = "measured_r_" + a + "|meas_r_" + a;
      m.velocity[i] = "measured_v_" + a + "|meas_v_" + a;
    }
    m.heading = "measured_psi|meas_psi";
    m.heading_rate = "measured_psi_dot|meas_psi_dot";
    return m;
  }
  if (name == kAcslPreset) {
    // ACSL flight stack (andrealaffly/ACSL-flightstack-accessories): five bracketed logger
    // fields, then values named by the header; the reference is "User-defined". Its frame is
    // z-down (the thrust is logged negative along z, the altitude is negative in flight).
    m.bracket_prefix_fields = 5;
    m.time = "Current time [s]";
    for (int i = 0; i < 3; ++i) {
      const std::string a = kAxis[i];
      m.position[i] = "Position " + a + " [m]";
      m.velocity[i] = "Velocity " + a + " [m/s]";
      m.setpoint[i] = "User-defined position " + a + " [m]";
      m.setpoint_velocity[i] = "User-defined velocity " + a + " [m/s]";
      m.setpoint_acceleration[i] = "User-defined acceleration " + a + " [m/s^2]";
    }
    m.heading = "Yaw [rad]";
    m.heading_rate = "Yaw_dot [rad/s]";
    m.setpoint_heading = "User-defined yaw [rad]";
    m.setpoint_heading_rate = "User-defined yaw_dot [rad/s]";
    m.setpoint_heading_acceleration = "User-defined yaw_dot_dot [rad/s^2]";
    m.z_down = true;
    m.heading_clockwise = true;
    return m;
  }
  if (name == kNanobenchPreset) {
    // NanoBench pid_aligned.csv (syediu/nanobench-iros2026): Vicon pose, yaw in degrees,
    // setpoints sp_ctrltarget_*; no setpoint derivatives, heading rate derived.
    m.time = "t";
    const char* p[3] = {"px", "py", "pz"};
    const char* v[3] = {"vx", "vy", "vz"};
    const char* s[3] = {"sp_ctrltarget_x", "sp_ctrltarget_y", "sp_ctrltarget_z"};
    for (int i = 0; i < 3; ++i) {
      m.position[i] = p[i];
      m.velocity[i] = v[i];
      m.setpoint[i] = s[i];
    }
    m.heading = "yaw";
    m.setpoint_heading = "sp_ctrltarget_yaw";
    m.angles_in_degrees = true;
    return m;
  }
  throw std::invalid_argument("unknown mapping preset '" + name +
                              "' (known: wayguide, wayguide_measured, acsl, nanobench)");
}

namespace {

void set_field(ColumnMapping& m, const std::string& key, const std::vector<std::string>& values,
               const std::string& where) {
  auto one = [&]() -> const std::string& {
    if (values.size() != 1) {
      throw std::invalid_argument(where + ": '" + key + "' takes one value, got " +
                                  std::to_string(values.size()));
    }
    return values[0];
  };
  auto three = [&](std::string(&dst)[3]) {
    if (values.size() != 3) {
      throw std::invalid_argument(where + ": '" + key +
                                  "' takes three column names (x, y, z), got " +
                                  std::to_string(values.size()));
    }
    for (int i = 0; i < 3; ++i) dst[i] = values[i];
  };
  auto number = [&]() {
    const double v = parse_field(one());
    if (!std::isfinite(v)) {
      throw std::invalid_argument(where + ": '" + key + "' must be a number, got '" + one() + "'");
    }
    return v;
  };
  // A count: a whole number in [0, 1000] (a value past int's range would be undefined behaviour
  // on the conversion; found by fuzz_column_mapping).
  auto count = [&]() {
    const double v = number();
    if (v != std::floor(v) || v < 0.0 || v > 1000.0) {
      throw std::invalid_argument(where + ": '" + key +
                                  "' must be a whole number in [0, 1000], got '" + one() + "'");
    }
    return static_cast<int>(v);
  };
  auto flag = [&]() {
    const std::string& v = one();
    if (v == "true" || v == "1" || v == "yes") return true;
    if (v == "false" || v == "0" || v == "no") return false;
    throw std::invalid_argument(where + ": '" + key + "' must be true or false, got '" + v + "'");
  };
  if (key == "time") m.time = one();
  else if (key == "time_scale") m.time_scale = number();
  else if (key == "position") three(m.position);
  else if (key == "velocity") three(m.velocity);
  else if (key == "heading") m.heading = one();
  else if (key == "heading_rate") m.heading_rate = one();
  else if (key == "setpoint") three(m.setpoint);
  else if (key == "setpoint_heading") m.setpoint_heading = one();
  else if (key == "setpoint_velocity") three(m.setpoint_velocity);
  else if (key == "setpoint_heading_rate") m.setpoint_heading_rate = one();
  else if (key == "setpoint_acceleration") three(m.setpoint_acceleration);
  else if (key == "setpoint_heading_acceleration") m.setpoint_heading_acceleration = one();
  else if (key == "length_scale") m.length_scale = number();
  else if (key == "angles_in_degrees") m.angles_in_degrees = flag();
  else if (key == "z_down") m.z_down = flag();
  else if (key == "heading_clockwise") m.heading_clockwise = flag();
  else if (key == "delimiter") {
    const std::string& d = one();
    if (d.size() != 1) throw std::invalid_argument(where + ": 'delimiter' must be one character");
    m.delimiter = d[0];
  } else if (key == "bracket_prefix_fields") m.bracket_prefix_fields = count();
  else if (key == "ignore_units_in_names") m.ignore_units_in_names = flag();
  else throw std::invalid_argument(where + ": unknown mapping key '" + key + "'");
}

}  // namespace

ColumnMapping parse_column_mapping(const std::string& yaml_text, const std::string& file,
                                   const ColumnMapping& base) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(file + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap())
    throw std::invalid_argument(file + ": a column mapping must be a YAML mapping");
  ColumnMapping m = base;
  // yaml-cpp's BadConversion (a list or map where a name goes) names no file: rethrown with it
  // (found by fuzz_column_mapping).
  try {
    if (root["preset"]) m = mapping_preset(root["preset"].as<std::string>());
    // yaml-cpp keeps both of two equal keys when iterating but answers root[key] with the first:
    // a key given twice is an error, not a silent choice.
    std::map<std::string, int> seen;
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      const std::string where = file + ":" + std::to_string(kv.first.Mark().line + 1);
      if (const auto [it, inserted] = seen.emplace(key, kv.first.Mark().line); !inserted)
        throw std::invalid_argument(where + ": '" + key + "': duplicate key (first at line " +
                                    std::to_string(it->second + 1) + ")");
      if (key == "preset") continue;
      std::vector<std::string> values;
      if (kv.second.IsSequence()) {
        for (const auto& v : kv.second) values.push_back(v.as<std::string>());
      } else if (kv.second.IsScalar()) {
        values.push_back(kv.second.as<std::string>());
      } else {
        throw std::invalid_argument(where + ": '" + key + "' must be a value or a list");
      }
      set_field(m, key, values, where);
    }
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(file + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return m;
}

void apply_mapping_override(ColumnMapping& mapping, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) {
    throw std::invalid_argument("mapping override '" + assignment + "': expected key=value");
  }
  const std::string key = trim(assignment.substr(0, eq));
  const std::string value = assignment.substr(eq + 1);
  std::vector<std::string> values;
  std::istringstream in(value);
  std::string part;
  while (std::getline(in, part, ':')) values.push_back(trim(part));
  if (values.empty()) values.emplace_back();
  set_field(mapping, key, values, "mapping override " + key);
}

}  // namespace wayguide::estimators
