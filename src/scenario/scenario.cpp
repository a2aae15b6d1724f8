#include "wayguide/scenario/scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <utility>

#include "wayguide/config/field_reader.hpp"
#include "wayguide/guidance/agsmc.hpp"
#include "wayguide/scenario/mission_file.hpp"
#include "wayguide/scenario/model_file.hpp"
#include "wayguide/sim/disturbances.hpp"

namespace wayguide::scenario {

using config::parse_number;

using config::ConfigError;
using config::load_yaml_file;
using config::parse_yaml_text;
using config::YamlMap;
namespace {

#include "paper_scenario.inc"  // kPaperScenarioYaml: experiments/paper/scenario.yaml at build time

Vector3 vec3(YamlMap& map, const std::string& key, const Vector3& fallback) {
  return map.vector(key, fallback, 3);
}

VehicleParams read_vehicle(YamlMap map) {
  VehicleParams v;
  config::read_fields(map, v);  // its field list: every key, rule and default
  map.finish();
  try {
    v.validate();
  } catch (const std::invalid_argument& e) {
    map.fail_here(e.what());
  }
  return v;
}

// A section that is one parameter struct, read through its field list (every key, rule and
// default); a key the list does not name is an error.
template <class T>
T read_section(YamlMap map) {
  T value;
  config::read_fields(map, value);
  map.finish();
  return value;
}

std::vector<Waypoint> read_waypoint_list(YamlMap& map, const std::string& key,
                                         std::uint64_t max_waypoints) {
  std::vector<Waypoint> list;
  const std::vector<YAML::Node> items = map.sequence(key);
  if (items.size() > max_waypoints)
    map.fail(key, fmt::format("{} waypoints, more than limits.max_waypoints = {} (raise it in the "
                              "scenario's limits section to allow more)",
                              items.size(), max_waypoints));
  for (std::size_t i = 0; i < items.size(); ++i) {
    const YAML::Node& item = items[i];
    const std::string where =
        map.where(item) + ": " + map.path() + "." + key + "[" + std::to_string(i) + "]";
    if (!item.IsSequence() || item.size() != 4)
      throw ConfigError(where + ": a waypoint is a list [x, y, z, psi]");
    Waypoint w;
    for (std::size_t j = 0; j < 3; ++j)
      w.position_g[static_cast<Eigen::Index>(j)] =
          parse_number(item[j], where + "[" + std::to_string(j) + "]");
    w.heading = config::parse_heading(item[3], where + "[3]");
    list.push_back(w);
  }
  return list;
}

Obstacle read_obstacle(YamlMap map, std::size_t index) {
  const std::string type = map.choice("type", "", {"box", "cylinder", "sphere"});
  Obstacle o;
  if (type == "box") {
    BoxObstacle b;
    b.min_corner = vec3(map, "min", b.min_corner);
    b.max_corner = vec3(map, "max", b.max_corner);
    o = b;
  } else if (type == "cylinder") {
    CylinderObstacle c;
    c.center_xy = map.vector("center", c.center_xy, 2);
    c.radius = map.positive("radius", 0.0);
    c.z_min = map.number("z_min", c.z_min);
    c.z_max = map.number("z_max", c.z_max);
    o = c;
  } else {
    SphereObstacle s;
    s.center = vec3(map, "center", s.center);
    s.radius = map.positive("radius", 0.0);
    o = s;
  }
  map.finish();
  try {
    validate_obstacle(o, index);
  } catch (const std::invalid_argument& e) {
    map.fail_here(e.what());
  }
  return o;
}

// The number of steps is known before anything flies: a duration of 1e300 s or a step of
// 1e-300 s is an error here, not a hang.
void check_step_count(YamlMap& s, const EndCondition& end, double step, std::uint64_t max_steps) {
  const bool fixed = end.mode == EndCondition::Mode::FixedDuration;
  const char* horizon_key = fixed ? "duration" : "time_limit";
  const double horizon = fixed ? end.duration : end.time_limit;
  const double steps = horizon / step;
  if (steps <= static_cast<double>(max_steps)) return;
  // Blame the step when the horizon alone, at the default step, would be within the limit.
  const bool step_is_why = s.has("step") && horizon / 0.01 <= static_cast<double>(max_steps);
  s.fail(step_is_why ? "step" : horizon_key,
         fmt::format("{} s at a step of {} s is {:.3g} steps, more than limits.max_steps = {} "
                     "(raise it in the scenario's limits section to allow more)",
                     horizon, step, steps, max_steps));
}

Environment read_environment(YamlMap map) {
  Environment env;
  if (map.has("bounds")) {
    YamlMap b = map.map("bounds");
    const Vector3 lo = vec3(b, "min", Vector3::Zero());
    const Vector3 hi = vec3(b, "max", Vector3::Zero());
    b.finish();
    if (!(hi.array() > lo.array()).all()) b.fail_here("max must be > min on every axis");
    env.bounds = std::make_pair(lo, hi);
  } else {
    map.node("bounds");
  }
  env.vehicle_radius = map.nonnegative("vehicle_radius", 0.0);
  env.safety_clearance = map.nonnegative("safety_clearance", 0.0);
  const std::vector<YAML::Node> obstacles = map.sequence("obstacles");
  for (std::size_t i = 0; i < obstacles.size(); ++i)
    env.obstacles.push_back(read_obstacle(
        YamlMap(obstacles[i], map.file(), map.path() + ".obstacles[" + std::to_string(i) + "]"),
        i));
  map.finish();
  return env;
}

// `waypoints.from_mission`: the mission file's items, in order, become the waypoint list. Its
// speeds set the reference's limits and its length the time limit, unless the scenario gives
// them; its extent and heights are checked before anything flies.
void fly_mission_file(Scenario& sc, YamlMap& w, bool end_given, bool time_limit_given) {
  std::filesystem::path file = w.string("from_mission", "");
  if (file.is_relative()) file = std::filesystem::path(sc.directory) / file;
  GroundStationMission mission;
  try {
    mission = read_mission_file(file.string(), sc.limits.max_place_distance,
                                static_cast<std::size_t>(sc.limits.max_waypoints),
                                MissionReading::Flight);
  } catch (const MissionFileError& e) {
    w.fail("from_mission", e.what());
  }
  for (std::size_t i = 0; i < mission.sequence.size(); ++i) {
    const double height = mission.sequence[i].position_g.z();
    if (!(std::abs(height) <= sc.limits.max_altitude))
      w.fail("from_mission",
             fmt::format("{}: waypoint {} of {} lies {:.6g} m above home, beyond "
                         "limits.max_altitude = {} m (an absolute altitude given as a relative "
                         "one? raise the limit in the scenario's limits section to allow more)",
                         file.string(), i + 1, mission.sequence.size(), height,
                         sc.limits.max_altitude));
  }
  sc.sim.waypoints = mission.sequence;
  sc.warnings.insert(sc.warnings.end(), mission.sequence_warnings.begin(),
                     mission.sequence_warnings.end());

  ReferenceFilterParams& r = sc.sim.reference;
  if (!r.limited()) {
    // The mission's fastest leg is the limit; each leg flies at its own speed.
    double fastest = std::isfinite(mission.hover_speed) ? mission.hover_speed : 0.0;
    for (const Waypoint& wp : mission.sequence)
      if (std::isfinite(wp.speed)) fastest = std::max(fastest, wp.speed);
    r.max_speed = fastest > 0.0 ? fastest : kDefaultMaxSpeed;
    r.max_acceleration = kDefaultMaxAcceleration;
    r.max_jerk = kDefaultMaxJerk;
  }
  if (!end_given) sc.sim.end.mode = EndCondition::Mode::AfterLastWaypoint;
  if (sc.sim.end.mode == EndCondition::Mode::AfterLastWaypoint && !time_limit_given) {
    // One and a half times the reference's own time along the legs and holds, and a minute:
    // room for the vehicle to settle at every waypoint.
    double seconds = 0.0;
    Vector3 here = sc.sim.initial_position;
    for (const Waypoint& wp : sc.sim.waypoints) {
      const double speed = std::isfinite(wp.speed) ? std::min(wp.speed, r.max_speed) : r.max_speed;
      seconds +=
          JerkLimitedProfile((wp.position_g - here).norm(), speed, r.max_acceleration, r.max_jerk)
              .duration() +
          wp.hold_time;
      here = wp.position_g;
    }
    sc.sim.end.time_limit = 1.5 * seconds + 60.0;
  }
  const double horizon = sc.sim.end.mode == EndCondition::Mode::FixedDuration
                             ? sc.sim.end.duration
                             : sc.sim.end.time_limit;
  const double steps = horizon / sc.sim.step;
  if (!(steps <= static_cast<double>(sc.limits.max_steps)))
    w.fail("from_mission",
           fmt::format("flying the mission may take {:.6g} s (simulation.time_limit), {:.3g} "
                       "steps at {} s, more than limits.max_steps = {} (raise it in the "
                       "scenario's limits section to allow more)",
                       horizon, steps, sc.sim.step, sc.limits.max_steps));
}

}  // namespace

MeasurementParams read_measurement(YamlMap m) {
  return read_section<MeasurementParams>(std::move(m));
}

namespace {

/// Which of `simulation:`'s end keys the file gives (a mission file may set the others).
struct EndGiven {
  bool end = false;
  bool time_limit = false;
};

/// `simulation:` and `divergence:`, with the checks between them.
EndGiven read_simulation(YamlMap& top, Scenario& sc) {
  YamlMap s = top.map("simulation");
  const EndGiven given{s.has("end"), s.has("time_limit")};
  sc.sim.step = s.positive("step", 0.01);
  const std::string end =
      s.choice("end", "fixed_duration", {"fixed_duration", "after_last_waypoint"});
  sc.sim.end.mode = end == "fixed_duration" ? EndCondition::Mode::FixedDuration
                                            : EndCondition::Mode::AfterLastWaypoint;
  sc.sim.end.duration = s.positive("duration", sc.sim.end.duration);
  sc.sim.end.hold_time = s.nonnegative("hold_time", sc.sim.end.hold_time);
  sc.sim.end.time_limit = s.positive("time_limit", sc.sim.end.time_limit);
  sc.sim.initial_position = vec3(s, "initial_position", Vector3::Zero());
  sc.sim.initial_heading = s.heading("initial_heading", 0.0);
  sc.sim.initial_position_offset = vec3(s, "initial_position_offset", Vector3::Zero());
  sc.sim.initial_velocity = vec3(s, "initial_velocity", Vector3::Zero());
  if (s.has("initial_attitude"))
    sc.sim.initial_attitude = vec3(s, "initial_attitude", Vector3::Zero());
  sc.sim.initial_rates = vec3(s, "initial_rates", Vector3::Zero());
  s.finish();
  if (sc.sim.step > 0.1) s.fail("step", "must be <= 0.1 s for the inner loops to be stable");
  check_step_count(s, sc.sim.end, sc.sim.step, sc.limits.max_steps);
  sc.sim.divergence = read_section<DivergenceParams>(top.map("divergence"));
  // A start beyond a divergence bound would end the flight at its first step.
  if (!(sc.sim.initial_position_offset.norm() < sc.sim.divergence.max_tracking_error))
    s.fail(
        "initial_position_offset",
        fmt::format("its length {} m must be below divergence.max_tracking_error = {} m",
                    sc.sim.initial_position_offset.norm(), sc.sim.divergence.max_tracking_error));
  if (sc.sim.initial_attitude &&
      !(initial_tilt(*sc.sim.initial_attitude) < sc.sim.divergence.max_tilt))
    s.fail("initial_attitude",
           fmt::format("it tilts the vehicle by {} rad, not below divergence.max_tilt = {} rad",
                       initial_tilt(*sc.sim.initial_attitude), sc.sim.divergence.max_tilt));
  return given;
}

/// `reference:`: the pole, and the speed, acceleration and jerk limits together.
void read_reference(YamlMap& top, Scenario& sc) {
  YamlMap r = top.map("reference");
  config::read_fields(r, sc.sim.reference);  // the pole
  // Limits are given together; one given, the others take these defaults.
  if (r.has("max_speed") || r.has("max_acceleration") || r.has("max_jerk")) {
    sc.sim.reference.max_speed = r.positive("max_speed", kDefaultMaxSpeed);
    sc.sim.reference.max_acceleration = r.positive("max_acceleration", kDefaultMaxAcceleration);
    sc.sim.reference.max_jerk = r.positive("max_jerk", kDefaultMaxJerk);
  }
  r.finish();
  try {
    sc.sim.reference.validate();
  } catch (const std::invalid_argument& e) {
    r.fail_here(e.what());
  }
}

/// `waypoints:`: the acceptance settings and the list, or a mission file to fly.
void read_waypoints(YamlMap& top, const YAML::Node& root, Scenario& sc, const EndGiven& given) {
  YamlMap w = top.map("waypoints");
  config::read_fields(w, sc.sim.supervisor);  // acceptance_radius, heading_tolerance
  sc.sim.waypoints = read_waypoint_list(w, "list", sc.limits.max_waypoints);
  const bool has_places = root[kPlacesSection.key].IsDefined();
  if (w.has("from_mission")) {
    if (w.has("list"))
      w.fail("from_mission", "give waypoints.list or waypoints.from_mission, not both");
    fly_mission_file(sc, w, given.end, given.time_limit);
  } else if (sc.sim.waypoints.empty() && !has_places) {
    w.fail("list",
           "the waypoint list is empty (give waypoints.list, waypoints.from_mission, or places "
           "to plan)");
  }
  w.finish();
}

/// `guidance_model:`: the gains the guidance designs on and ρ̂, from a model file or given.
void read_guidance_model(YamlMap& top, Scenario& sc) {
  // The gains the guidance designs on: the inner loop's by default (docs/model.md §3).
  sc.guidance_model.stiffness << sc.sim.inner_loop.K3, sc.sim.inner_loop.K1.z();
  sc.guidance_model.damping << sc.sim.inner_loop.K4, sc.sim.inner_loop.K2.z();
  if (top.has("guidance_model")) {
    YamlMap gm = top.map("guidance_model");
    if (gm.has("from_file")) {
      std::filesystem::path model = gm.string("from_file", "");
      if (model.is_relative()) model = std::filesystem::path(sc.directory) / model;
      try {
        const IdentifiedModel m = load_model_file(model.string(), sc.guidance_model);
        sc.guidance_model = m.gains;
        sc.warnings.insert(sc.warnings.end(), m.warnings.begin(), m.warnings.end());
        sc.rho_hat = m.rho;
        sc.channel_rho_hat = m.channel_rho;
      } catch (const ConfigError& e) {
        gm.fail("from_file", e.what());
      }
    }
    sc.guidance_model.stiffness = gm.positive_vector("stiffness", sc.guidance_model.stiffness, 4);
    sc.guidance_model.damping = gm.positive_vector("damping", sc.guidance_model.damping, 4);
    if (gm.has("rho")) {
      // A bound given here replaces the file's, per-channel bounds included.
      sc.rho_hat = gm.nonnegative("rho", 0.0);
      sc.channel_rho_hat.setConstant(-1.0);
    } else {
      gm.node("rho");
    }
    gm.finish();
  } else {
    top.node("guidance_model");
  }
}

/// `guidance:`: the laws to fly and each law's parameters, kept as given.
void read_guidance(YamlMap& top, const YAML::Node& root, Scenario& sc) {
  YamlMap g = top.map("guidance");
  const std::vector<YAML::Node> laws = g.sequence("laws");
  for (const auto& law : laws) {
    if (!law.IsScalar()) g.fail("laws", "expected a list of guidance names");
    sc.guidance_names.push_back(law.Scalar());
  }
  if (sc.guidance_names.empty())
    sc.guidance_names = {AgsmcGuidance::kName, UnsupervisedGuidance::kName};
  YAML::Node params(YAML::NodeType::Map);
  if (root["guidance"] && root["guidance"].IsMap()) {
    for (const auto& item : root["guidance"]) {
      if (!item.first.IsScalar()) g.fail_here("guidance law names must be plain text");
      const std::string& key = item.first.Scalar();
      if (key == "laws") continue;
      if (!item.second.IsMap() && !item.second.IsNull())
        g.fail(key, "the parameters of a guidance law are a mapping");
      params[key] = item.second;
      g.node(key);
    }
  }
  sc.guidance_params = params;
  g.finish();
}

/// The sections other parts of wayguide read (places, obstacles, ...), kept as given.
void read_extension_sections(YamlMap& top, const YAML::Node& root, Scenario& sc) {
  YAML::Node extra(YAML::NodeType::Map);
  for (const ScenarioSection& section : kExtensionSections) {
    if (root[section.key]) {
      extra[section.key] = root[section.key];
      top.node(section.key);
    }
  }
  sc.extra = extra;
}

}  // namespace

Scenario parse_scenario_node(const YAML::Node& root, const std::string& file) {
  Scenario sc;
  sc.file = file;
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();
  sc.directory = dir.empty() ? "." : dir.string();
  if (!root.IsMap()) throw ConfigError(file + ": a scenario is a YAML mapping of sections");
  sc.yaml = YAML::Dump(root) + "\n";
  YamlMap top(root, file, "");

  sc.name = top.string("name", std::filesystem::path(file).stem().string());
  sc.sim.seed = top.unsigned_integer("seed", 1);
  if (top.has("limits")) sc.limits = read_section<ScenarioLimits>(top.map("limits"));
  else top.node("limits");

  const EndGiven given = read_simulation(top, sc);
  sc.sim.vehicle = read_vehicle(top.map("vehicle"));
  if (top.has("controller_vehicle"))
    sc.sim.controller_vehicle = read_vehicle(top.map("controller_vehicle"));
  else top.node("controller_vehicle");
  sc.sim.inner_loop = read_section<InnerLoopGains>(top.map("inner_loop"));
  read_reference(top, sc);
  read_waypoints(top, root, sc, given);
  if (top.has("measurement")) sc.measurement = read_measurement(top.map("measurement"));
  else top.node("measurement");
  if (top.has("environment")) sc.sim.environment = read_environment(top.map("environment"));
  else top.node("environment");

  // Disturbances: validated now by building them once, built again for every run.
  sc.disturbances = top.node("disturbances");
  if (sc.disturbances && !sc.disturbances.IsSequence())
    top.fail("disturbances", "expected a list of disturbances, each with a type");
  sc.file = file;
  (void)build_disturbance(sc);

  read_guidance_model(top, sc);
  read_guidance(top, root, sc);
  read_extension_sections(top, root, sc);
  top.finish();

  try {
    sc.sim.validate();
  } catch (const std::invalid_argument& e) {
    if (!(sc.sim.waypoints.empty() && sc.extra[kPlacesSection.key]))
      throw ConfigError(file + ": " + e.what());
  }
  return sc;
}

Scenario parse_scenario(const std::string& text, const std::string& file) {
  return parse_scenario_node(parse_yaml_text(text, file), file);
}

YAML::Node load_scenario_tree(const std::string& file, bool lists_may_change) {
  const std::string text = config::read_input_file(file);
  std::vector<config::SequenceBound> bounds;
  if (!lists_may_change) {
    // Where the file does not name a limit, the default holds for certain: a list past it is
    // refused while the text is parsed (a list of 10⁶ waypoints in a fraction of a second, not
    // after a tree of gigabytes). A file that names the limit, even in a comment, is parsed whole
    // and checked against its own value as before.
    const ScenarioLimits defaults;
    const std::string raise = "the scenario's limits section";
    if (text.find("max_waypoints") == std::string::npos)
      bounds.push_back({"waypoints.list", static_cast<std::size_t>(defaults.max_waypoints),
                        "limits.max_waypoints", "waypoints", raise});
    if (text.find("max_places") == std::string::npos)
      bounds.push_back({std::string(kPlacesSection.key) + ".list",
                        static_cast<std::size_t>(defaults.max_places), "limits.max_places",
                        "places", raise});
  }
  return config::parse_yaml_text(text, file, bounds);
}

bool changes_bounded_lists(const std::string& path) {
  for (const std::string& section :
       {std::string("limits"), std::string("waypoints"), std::string(kPlacesSection.key)})
    if (path.compare(0, section.size(), section) == 0 &&
        (path.size() == section.size() || path[section.size()] == '.'))
      return true;
  return false;
}

Scenario load_scenario(const std::string& file) {
  return parse_scenario_node(load_scenario_tree(file), file);
}

Scenario paper_scenario() {
  Scenario sc = parse_scenario(kPaperScenarioYaml, "<built-in paper scenario>");
  sc.directory = ".";
  return sc;
}

std::unique_ptr<Disturbance> build_disturbance(const Scenario& scenario) {
  auto sum = std::make_unique<SumDisturbance>();
  if (scenario.disturbances && scenario.disturbances.IsSequence()) {
    std::size_t i = 0;
    for (const auto& item : scenario.disturbances) {
      YamlMap map(item, scenario.file, "disturbances[" + std::to_string(i++) + "]");
      std::unique_ptr<Disturbance> term = build_disturbance_term(map);
      try {
        term->check_horizon(scenario.sim.end.horizon());
      } catch (const std::invalid_argument& e) {
        map.fail_here(e.what());
      }
      sum->add(std::move(term));
    }
  }
  return sum;
}

}  // namespace wayguide::scenario
