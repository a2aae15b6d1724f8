#pragma once
/// @file
/// The obstacle environment as JSON (obstacles.json of a run, the environment of plan.json):
/// the same fields and units as the scenario file's `environment:` section.

#include <nlohmann/json.hpp>

#include "wayguide/sim/environment.hpp"

namespace wayguide::scenario {

/// The environment as DIR/obstacles.json holds it: bounds, vehicle_radius, safety_clearance and
/// the obstacles ({"type": "box", "min", "max"}, {"type": "cylinder", "center", "radius",
/// "z_min", "z_max"}, {"type": "sphere", "center", "radius"}; metres).
nlohmann::json environment_json(const Environment& env);

}  // namespace wayguide::scenario
