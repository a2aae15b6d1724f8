// The scenario step of a build with the planners: a scenario with an unordered set of places is
// planned into its waypoint list before it flies (planners/, docs/planning.md). Compiled only
// when the planners are built (CMakeLists.txt).
#include <iostream>

#include "commands.hpp"
#include "wayguide/planners/scenario_planning.hpp"

namespace wayguide::cli {
namespace {

void plan_places(scenario::Scenario& scenario) {
  if (!planners::has_places(scenario)) return;
  const planners::PlanResult result = planners::plan_scenario(scenario);
  std::cerr << "planned " << result.order.size() << " places into " << result.sequence.size()
            << " waypoints (" << result.total_length << " m, "
            << (result.exact ? "exact" : "heuristic") << " order, " << result.total_seconds
            << " s)\n";
}

}  // namespace
}  // namespace wayguide::cli

WAYGUIDE_SCENARIO_STEP(plan_places, wayguide::cli::plan_places);
