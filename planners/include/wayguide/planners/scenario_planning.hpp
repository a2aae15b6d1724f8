#pragma once
/// @file
/// The planners' side of the scenario file (docs/planning.md), the one place where the planners
/// meet the scenario schema: `places:` (the unordered set, or a ground-station mission file) and
/// `planning:` (the options), read from scenario::Scenario::extra into the typed PlanProblem and
/// PlanOptions that the planning algorithms (plan.hpp, library wayguide_planners_algorithms)
/// take; and what `wayguide plan` writes (the mission scenario, plan.json).

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "wayguide/config/field_reader.hpp"
#include "wayguide/planners/plan.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide::planners {

/// True when the scenario has a `places:` key.
bool has_places(const scenario::Scenario& scenario);

/// The problem and options a scenario states. Throws config::ConfigError naming file, line and key
/// (unknown keys, wrong types, both `list` and `mission_file`, `places` beside `waypoints.list`).
PlanProblem problem_from_scenario(const scenario::Scenario& scenario, PlanOptions& options);

/// Plans the scenario's places and puts the waypoints into scenario.sim.waypoints.
PlanResult plan_scenario(scenario::Scenario& scenario);

/// The same for a problem already read with problem_from_scenario() (which says its warnings;
/// reading it once says them once).
PlanResult plan_scenario(scenario::Scenario& scenario, const PlanProblem& problem,
                         const PlanOptions& options);

/// The complete scenario YAML that `wayguide run` flies: the scenario file with `places` and
/// `planning` removed and `waypoints.list` set to the planned sequence.
std::string mission_scenario_yaml(const scenario::Scenario& scenario, const PlanResult& result);

/// The key tables of docs/planning.md, (block name, rows), from the field list that
/// problem_from_scenario reads the `planning` section with; a test checks that the document
/// holds exactly these. `planning.home` is read by hand and is not among them.
std::vector<std::pair<std::string, std::vector<config::FieldRow>>> planning_field_tables();

/// Everything tools/plot_plan.py draws: bounds, obstacles, start, places, legs, waypoints.
nlohmann::json plan_json(const PlanProblem& problem, const PlanResult& result,
                         bool reproducible = false);

}  // namespace wayguide::planners
