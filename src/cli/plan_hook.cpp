// The hook `wayguide run` calls on every scenario before it flies: a scenario with an unordered
// set of places is planned into its waypoint list first (planners/, docs/planning.md).
#include <iostream>

#include "commands.hpp"

#ifdef WAYGUIDE_HAS_PLANNERS
#include "wayguide/planners/scenario_planning.hpp"
#endif

namespace wayguide::cli {
namespace {

// The planners' top-level keys must be known before any scenario is read, with or without the
// planners built (without them, prepare_scenario() gives the clear error below instead of an
// "unknown key"). Registered at start-up: the registry is a function-local static in io.
const bool kPlanningKeysRegistered = [] {
  scenario::allow_extra_scenario_key("places");
  scenario::allow_extra_scenario_key("planning");
  return true;
}();

bool has_places(const scenario::Scenario& scenario) {
  return scenario.extra && scenario.extra.IsMap() && scenario.extra["places"].IsDefined();
}

}  // namespace

void prepare_scenario(scenario::Scenario& scenario) {
  (void)kPlanningKeysRegistered;
  if (!has_places(scenario)) return;
#ifdef WAYGUIDE_HAS_PLANNERS
  const planners::PlanResult result = planners::plan_scenario(scenario);
  std::cerr << "planned " << result.order.size() << " places into " << result.sequence.size()
            << " waypoints (" << result.total_length << " m, "
            << (result.exact ? "exact" : "heuristic") << " order, " << result.total_seconds
            << " s)\n";
#else
  throw config::ConfigError(scenario.file +
                            ": the scenario gives places to plan, but this build has no planners "
                            "(configure with -DWAYGUIDE_WITH_PLANNERS=ON and install libompl-dev)");
#endif
}

}  // namespace wayguide::cli
