// Flies the built-in paper scenario with the unsupervised guidance through the installed
// libraries and prints the version and the outcome.
#include <cstdio>

#include "wayguide/app/run.hpp"
#include "wayguide/scenario/guidance_registry.hpp"
#include "wayguide/scenario/scenario.hpp"
#include "wayguide/version.hpp"

int main() {
  const wayguide::scenario::Scenario scenario = wayguide::scenario::paper_scenario();
  const auto registry = wayguide::scenario::GuidanceRegistry::with_core_laws();
  const wayguide::RunResult result =
      wayguide::app::run_guidance(scenario, "unsupervised", registry);
  std::printf("wayguide %s: %s, %zu/%zu waypoints\n", wayguide::version_string(),
              wayguide::to_string(result.status), result.metrics.waypoints_reached,
              result.metrics.waypoints_total);
  return result.status == wayguide::MissionStatus::Completed ? 0 : 1;
}
