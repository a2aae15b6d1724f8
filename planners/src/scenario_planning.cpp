#include "wayguide/planners/scenario_planning.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>

#include "wayguide/config/field_reader.hpp"
#include "wayguide/config/messages.hpp"
#include "wayguide/config/number_format.hpp"
#include "wayguide/config/yaml_util.hpp"
#include "wayguide/scenario/environment_json.hpp"
#include "wayguide/scenario/mission_file.hpp"

namespace wayguide::planners {
namespace {

Place read_place(const YAML::Node& item, const std::string& file, std::size_t index) {
  const std::string path = "places.list[" + std::to_string(index) + "]";
  Place place;
  if (item.IsSequence()) {
    config::YamlMap context(YAML::Node(YAML::NodeType::Map), file, path);
    const std::string where = context.where(item) + ": " + path;
    if (item.size() != 4)
      throw config::ConfigError(where + ": a place is [x, y, z, psi] or {name, position, heading}");
    for (std::size_t j = 0; j < 3; ++j)
      place.pose.position_g[static_cast<Eigen::Index>(j)] =
          config::parse_number(item[j], where + "[" + std::to_string(j) + "]");
    place.pose.heading = config::parse_heading(item[3], where + "[3]");
    return place;
  }
  config::YamlMap map(item, file, path);
  if (!item.IsMap()) map.fail_here("a place is [x, y, z, psi] or {name, position, heading}");
  place.name = map.string("name", "");
  if (!map.has("position")) map.fail_here("a place needs a position [x, y, z]");
  const Eigen::VectorXd p = map.vector("position", Eigen::VectorXd::Zero(3), 3);
  place.pose.position_g = p;
  place.pose.heading = map.heading("heading", 0.0);
  map.finish();
  return place;
}

}  // namespace

bool has_places(const scenario::Scenario& scenario) {
  return scenario.extra && scenario.extra.IsMap() &&
         scenario.extra[scenario::kPlacesSection.key].IsDefined();
}

PlanProblem problem_from_scenario(const scenario::Scenario& scenario, PlanOptions& options) {
  const std::string& file = scenario.file;
  YAML::Node places_node = scenario.extra[scenario::kPlacesSection.key];
  config::YamlMap places(places_node, file, "places");
  if (!places_node.IsMap()) places.fail_here("expected a mapping with `list` or `mission_file`");
  if (!scenario.sim.waypoints.empty())
    places.fail_here(
        "the scenario gives both waypoints.list and places: give one (places are "
        "planned into the waypoint list)");

  PlanProblem problem;
  problem.environment = scenario.sim.environment;
  problem.start.position_g = scenario.sim.initial_position;
  problem.start.heading = scenario.sim.initial_heading;
  problem.acceptance_radius = scenario.sim.supervisor.acceptance_radius;

  const bool has_list = places.has("list");
  const bool has_file = places.has("mission_file");
  if (has_list == has_file)
    places.fail_here(has_list ? "give either places.list or places.mission_file, not both"
                              : "give places.list or places.mission_file");
  const scenario::ScenarioLimits& limits = scenario.limits;
  if (has_list) {
    const std::vector<YAML::Node> items = places.sequence("list");
    for (std::size_t i = 0; i < items.size(); ++i) {
      problem.places.push_back(read_place(items[i], file, i));
      const double distance =
          (problem.places.back().pose.position_g - problem.start.position_g).norm();
      if (!(distance <= limits.max_place_distance)) {
        const config::YamlMap context(YAML::Node(YAML::NodeType::Map), file, "places");
        throw config::ConfigError(fmt::format(
            "{}: places.list[{}]: {:.6g} m from the start, more than limits.max_place_distance = "
            "{} m (raise it in the scenario's limits section to allow more)",
            context.where(items[i]), i, distance, limits.max_place_distance));
      }
    }
    if (problem.places.empty()) places.fail("list", "the list of places is empty");
  } else {
    std::filesystem::path mission = places.string("mission_file", "");
    if (mission.is_relative()) mission = std::filesystem::path(scenario.directory) / mission;
    try {
      scenario::GroundStationMission m =
          scenario::read_mission_file(mission.string(), limits.max_place_distance,
                                      static_cast<std::size_t>(limits.max_waypoints));
      problem.places = std::move(m.places);
      problem.home = m.home;
      for (const std::string& w : m.warnings) config::warning(w);
    } catch (const scenario::MissionFileError& e) {
      places.fail("mission_file", e.what());
    }
  }
  // The order is planned over all pairs of places: n² legs.
  if (problem.places.size() > limits.max_places)
    places.fail(has_list ? "list" : "mission_file",
                fmt::format("{} places, more than limits.max_places = {} (raise it in the "
                            "scenario's limits section to allow more)",
                            problem.places.size(), limits.max_places));
  if (places.has("final")) {
    const std::string final_name = places.string("final", "");
    for (std::size_t i = 0; i < problem.places.size(); ++i)
      if (problem.places[i].name == final_name) problem.final_place = i;
    if (!problem.final_place) {
      char* end = nullptr;
      const unsigned long index = std::strtoul(final_name.c_str(), &end, 10);
      if (end != final_name.c_str() && *end == '\0' && index >= 1 && index <= problem.places.size())
        problem.final_place = index - 1;
      else
        places.fail("final", "'" + final_name + "' is neither the name nor the number (1.." +
                                 std::to_string(problem.places.size()) + ") of a place");
    }
  }
  places.finish();

  // `extra` is const here: a missing key must not be looked up into an invalid node.
  const YAML::Node planning_node = scenario.extra[scenario::kPlanningSection.key].IsDefined()
                                       ? scenario.extra[scenario::kPlanningSection.key]
                                       : YAML::Node(YAML::NodeType::Map);
  config::YamlMap planning(planning_node, file, "planning");
  // "planner" first in the unknown key's "known here" list, as it was before the seed.
  planning.node("planner");
  const bool max_roadmap_given = planning.has("max_roadmap_samples");
  config::read_fields(planning, options);  // its field list: every key, rule and default
  // Without its own value the roadmap's ceiling is at least its start.
  ConnectorParams& c = options.connector;
  if (!max_roadmap_given)
    c.max_roadmap_samples = std::max(c.max_roadmap_samples, c.roadmap_samples);
  options.max_waypoints = static_cast<std::size_t>(limits.max_waypoints);
  if (planning.has("home")) {
    const Eigen::VectorXd home = planning.vector("home", Eigen::VectorXd::Zero(3), 3);
    if (std::abs(home[0]) > 90.0 || std::abs(home[1]) > 180.0)
      planning.fail("home", "expected [latitude (±90°), longitude (±180°), altitude (m)]");
    problem.home = {home[0], home[1], home[2]};
  }
  planning.finish();
  try {
    options.validate();
  } catch (const std::invalid_argument& e) {
    planning.fail_here(e.what());
  }
  return problem;
}

std::vector<std::pair<std::string, std::vector<config::FieldRow>>> planning_field_tables() {
  return {{"planning", config::field_rows<PlanOptions>("planning.")}};
}

PlanResult plan_scenario(scenario::Scenario& scenario) {
  PlanOptions options;
  const PlanProblem problem = problem_from_scenario(scenario, options);
  return plan_scenario(scenario, problem, options);
}

PlanResult plan_scenario(scenario::Scenario& scenario, const PlanProblem& problem,
                         const PlanOptions& options) {
  PlanResult result;
  try {
    result = plan_mission(problem, options);
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(scenario.file + ": " + e.what());
  } catch (const UnreachableError& e) {
    throw config::ConfigError(scenario.file + ": " + e.what());
  }
  scenario.sim.waypoints = result.waypoints();
  try {
    scenario.sim.validate();
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(scenario.file + ": " + e.what());
  }
  return result;
}

std::string mission_scenario_yaml(const scenario::Scenario& scenario, const PlanResult& result) {
  if (scenario.file == "<built-in>")
    throw std::invalid_argument("a mission file is written from a scenario file");
  YAML::Node root = config::load_yaml_file(scenario.file);
  for (const scenario::ScenarioSection& section :
       {scenario::kPlacesSection, scenario::kPlanningSection})
    root.remove(section.key);
  YAML::Node list(YAML::NodeType::Sequence);
  for (const SequenceWaypoint& w : result.sequence) {
    YAML::Node item(YAML::NodeType::Sequence);
    item.SetStyle(YAML::EmitterStyle::Flow);
    for (int k = 0; k < 3; ++k) item.push_back(config::format_number(w.waypoint.position_g[k]));
    item.push_back(config::format_number(w.waypoint.heading));
    list.push_back(item);
  }
  if (!root["waypoints"] || !root["waypoints"].IsMap())
    root["waypoints"] = YAML::Node(YAML::NodeType::Map);
  root["waypoints"]["list"] = list;
  // The mission lands in another folder: keep relative file references pointing where they did.
  if (root["guidance_model"] && root["guidance_model"]["from_file"]) {
    std::filesystem::path model = root["guidance_model"]["from_file"].as<std::string>();
    if (model.is_relative())
      root["guidance_model"]["from_file"] =
          std::filesystem::absolute(std::filesystem::path(scenario.directory) / model).string();
  }
  YAML::Emitter out;
  out << root;
  std::ostringstream text;
  text << "# Planned by `wayguide plan` from " << scenario.file << " (planner " << result.planner
       << ", seed " << result.seed << ", " << (result.exact ? "exact" : "heuristic") << " order, "
       << result.sequence.size() << " waypoints, " << config::format_number(result.total_length)
       << " m).\n# Fly it with `wayguide run <this file>`.\n"
       << out.c_str() << "\n";
  return text.str();
}

nlohmann::json plan_json(const PlanProblem& problem, const PlanResult& result, bool reproducible) {
  using nlohmann::json;
  const auto vec = [](const Vector3& p) { return json::array({p.x(), p.y(), p.z()}); };
  // The environment as a run's obstacles.json holds it, then the plan's own keys.
  json j = scenario::environment_json(problem.environment);
  j["start"] = {{"position", vec(problem.start.position_g)}, {"heading", problem.start.heading}};
  json places = json::array();
  for (std::size_t i = 0; i < problem.places.size(); ++i) {
    const Place& p = problem.places[i];
    places.push_back({{"name", p.name.empty() ? std::to_string(i + 1) : p.name},
                      {"position", vec(p.pose.position_g)},
                      {"heading", p.pose.heading}});
  }
  j["places"] = places;
  j["order"] = result.order;
  json legs = json::array();
  for (const Leg& leg : result.legs) {
    json path = json::array();
    for (const Vector3& p : leg.path) path.push_back(vec(p));
    legs.push_back({{"length", leg.length}, {"min_clearance", leg.min_clearance}, {"path", path}});
  }
  j["legs"] = legs;
  json waypoints = json::array();
  for (const SequenceWaypoint& w : result.sequence) {
    json item = {{"position", vec(w.waypoint.position_g)}, {"heading", w.waypoint.heading}};
    item["place"] = w.place ? json(*w.place) : json(nullptr);
    waypoints.push_back(item);
  }
  j["waypoints"] = waypoints;
  j["total_length_m"] = result.total_length;
  j["straight_length_in_order_m"] = result.straight_length_in_order;
  j["straight_lower_bound_m"] = result.straight_lower_bound;
  j["min_segment_clearance_m"] = result.min_segment_clearance;
  j["required_clearance_m"] = result.required_clearance;
  j["exact"] = result.exact;
  j["planner"] = result.planner;
  j["seed"] = result.seed;
  j["roadmap_milestones"] = result.roadmap_milestones;
  j["cut_by_time_budget"] = result.cut_by_time_budget;
  if (reproducible) {
    j["planning_time_s"] = nullptr;
  } else {
    j["planning_time_s"] = {{"total", result.total_seconds},
                            {"connect", result.connect_seconds},
                            {"order", result.order_seconds}};
  }
  return j;
}

}  // namespace wayguide::planners
