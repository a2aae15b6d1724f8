#pragma once
/// @file
/// Scenario files (YAML): vehicle, inner loops, reference, waypoints, disturbances, guidance laws
/// and their parameters, environment, duration. docs/scenarios.md lists every key.
/// `experiments/paper/scenario.yaml` is the paper's scenario and `paper_scenario()` the same
/// built in.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "wayguide/config/yaml_util.hpp"
#include "wayguide/fields.hpp"
#include "wayguide/guidance/reduced_model.hpp"
#include "wayguide/sim/measurement.hpp"
#include "wayguide/sim/simulator.hpp"
#include "wayguide/vehicle/disturbance.hpp"

namespace wayguide::scenario {

/// Bounds on the work and memory a scenario may ask for, checked when it is read, before
/// anything flies (docs/reliability.md lists them). A scenario raises them in its `limits`
/// section.
struct ScenarioLimits {
  std::uint64_t max_steps = 1000000;     ///< simulation steps: duration (or time_limit) / step
  std::uint64_t max_waypoints = 100000;  ///< waypoints, listed or planned
  std::uint64_t max_places = 1000;       ///< places to plan a route through (the order is n²)
  double max_place_distance = 50000.0;   ///< m, the farthest a place may lie from home
  double max_altitude = 5000.0;  ///< m, the largest |height above home| of a mission's waypoint

  /// The fields, once (wayguide/fields.hpp): file keys, units, rules and meanings, from which
  /// the scenario reader and the table in docs/scenarios.md follow.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"max_steps", "", "most simulation steps: `duration` (or `time_limit`) / `step`",
             FieldRule::Positive},
            self.max_steps);
    v.field({"max_waypoints", "", "most waypoints, listed or planned (after splitting long steps)",
             FieldRule::Positive},
            self.max_waypoints);
    v.field(
        {"max_places", "", "most places to plan a route through (the order looks at every pair)",
         FieldRule::Positive},
        self.max_places);
    v.field({"max_place_distance", "m",
             "the farthest a place may lie from the start (a mission file's waypoint from home)",
             FieldRule::Positive},
            self.max_place_distance);
    v.field({"max_altitude", "m",
             "the largest height above (or below) home of a mission file's waypoint",
             FieldRule::Positive},
            self.max_altitude);
  }
};

/// The reference limits a scenario gets when it gives some of them (or flies a mission file)
/// but not these: m/s, m/s², m/s³. A gentle jerk keeps the AGSMC's switching channels calm at
/// speed (at 5 m/s³ its heading gain grows until the flight diverges, docs/missions.md).
inline constexpr double kDefaultMaxSpeed = 5.0;
inline constexpr double kDefaultMaxAcceleration = 1.0;
inline constexpr double kDefaultMaxJerk = 1.0;

/// A scenario as read from its file: the simulation configuration plus what is built per run
/// (guidance laws and disturbances are built fresh for every run from these nodes).
struct Scenario {
  std::string name = "paper";
  std::string file = "<built-in>";  ///< where it was read from, for messages
  std::string directory = ".";      ///< relative paths in the file resolve against this
  SimulationConfig sim;
  ReducedModelGains guidance_model;         ///< the gains the guidance designs on
  std::vector<std::string> guidance_names;  ///< laws to run by default
  YAML::Node guidance_params;               ///< mapping name → parameters (may be null)
  YAML::Node disturbances;                  ///< the `disturbances` list (may be null: none)
  YAML::Node extra;       ///< top-level keys owned by other targets (planning, ...)
  double rho_hat = -1.0;  ///< identified disturbance bound, when a model file gave one
  /// Per-channel bounds (x, y, z, heading: m, m, m, rad) of the identified disturbance, when the
  /// model file gave them; negative when unknown.
  Eigen::Vector4d channel_rho_hat = Eigen::Vector4d::Constant(-1.0);
  /// What the guidance sees (`measurement:`); ideal (the true state) by default.
  MeasurementParams measurement;
  ScenarioLimits limits;
  /// What loading noted without refusing (a model file's channel left at its nominal gains, a
  /// mission file's commands that are not flown, ...), one line per kind: `wayguide run` prints
  /// them once.
  std::vector<std::string> warnings;
  /// The scenario as flown, as YAML text: the file's tree after any overrides (`run --set`, a
  /// campaign's settings), recorded in the result folder's manifest.json.
  std::string yaml;
};

/// Reads a `measurement:` mapping (position_noise, velocity_noise, heading_noise,
/// heading_rate_noise: σ in m, m/s, rad, rad/s; delay: s). Negative, NaN or unknown keys: a
/// ConfigError naming the file, the line and the key. Scenarios and campaign settings share it.
MeasurementParams read_measurement(config::YamlMap map);

/// Reads and validates a scenario file. Unknown keys, wrong types, NaN, non-positive masses or
/// gains, an empty waypoint list, a key given twice, more steps or waypoints than `limits`
/// allow: a ConfigError naming the file, the line and the key.
Scenario load_scenario(const std::string& file);

/// The YAML tree of a scenario file, for a caller that edits it before parse_scenario_node. A
/// `waypoints.list` or `places.list` past the default limit is refused while the file is parsed
/// (file, line, the limit), unless the file names that limit or `lists_may_change` says that the
/// caller's overrides may change them (changes_bounded_lists): then the whole tree is read and
/// its own limits are checked by parse_scenario_node.
YAML::Node load_scenario_tree(const std::string& file, bool lists_may_change = false);

/// Whether an override at the dotted `path` (a `--set`, a campaign setting) may change what
/// load_scenario_tree bounds: the limits, or the waypoint and place lists themselves.
bool changes_bounded_lists(const std::string& path);

/// Parses a scenario from YAML text (`file` is used in messages and to resolve relative paths).
Scenario parse_scenario(const std::string& text, const std::string& file);

/// Parses an already loaded YAML tree (campaigns edit the tree, then parse it here, so every
/// override goes through the same validation).
Scenario parse_scenario_node(const YAML::Node& root, const std::string& file);

/// The paper's scenario (docs/model.md), identical to experiments/paper/scenario.yaml.
Scenario paper_scenario();

/// Builds the scenario's disturbance (the sum of its `disturbances` list).
std::unique_ptr<Disturbance> build_disturbance(const Scenario& scenario);

/// Builds one disturbance term from a YAML mapping with a `type` key. Types are registered in
/// src/scenario/disturbance_config.cpp: none, sinusoid, constant, step (and more as they land).
std::unique_ptr<Disturbance> build_disturbance_term(config::YamlMap& map);

/// A top-level section of a scenario file that the scenario keeps, unread, in Scenario::extra for
/// the target that reads it.
struct ScenarioSection {
  const char* key;     ///< the top-level key
  const char* reader;  ///< the target that reads it, for messages
};
/// The planners' unordered places to visit and their options (docs/planning.md).
inline constexpr ScenarioSection kPlacesSection{"places", "planners"};
inline constexpr ScenarioSection kPlanningSection{"planning", "planners"};
/// Every section the schema keeps for another target: one table, read-only, known whichever
/// targets are built (so a build without the planners says what is missing, not "unknown key").
inline constexpr ScenarioSection kExtensionSections[] = {kPlacesSection, kPlanningSection};

}  // namespace wayguide::scenario
