// The shipped forest (experiments/forest/scenario.yaml): planned, written as a mission, and flown
// by the AGSMC and the unsupervised guidance under the paper's disturbances.
#include <gtest/gtest.h>

#include <cstdio>

#include "commands.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/guidance/agsmc.hpp"
#include "wayguide/planners/scenario_planning.hpp"
#include "wayguide/scenario/scenario.hpp"
#include "wayguide/sim/disturbances.hpp"

namespace wayguide::planners {
namespace {

scenario::Scenario forest() { return scenario::load_scenario(WAYGUIDE_FOREST_SCENARIO); }

// Planned once for the whole suite: the flights below share it.
struct PlannedForest {
  scenario::Scenario scenario;
  PlanResult result;
};
const PlannedForest& planned_forest() {
  static const PlannedForest planned = [] {
    PlannedForest p{forest(), {}};
    p.result = plan_scenario(p.scenario);
    return p;
  }();
  return planned;
}

TEST(Forest, EveryLegIsFoundAndTheSegmentsKeepThePlannedClearance) {
  const PlannedForest& f = planned_forest();
  EXPECT_EQ(f.result.order.size(), 8u);
  EXPECT_EQ(f.result.legs.size(), 8u);
  EXPECT_TRUE(f.result.exact);
  EXPECT_FALSE(f.result.cut_by_time_budget);
  EXPECT_GE(f.result.min_segment_clearance, f.result.required_clearance - 1e-3);
  EXPECT_GE(f.result.total_length, f.result.straight_lower_bound);
  EXPECT_EQ(f.scenario.sim.waypoints.size(), f.result.sequence.size());
  EXPECT_GE(f.scenario.sim.environment.obstacles.size(), 30u);
}

TEST(Forest, AgsmcFliesTheMissionKeepingTheRequiredClearance) {
  const PlannedForest& f = planned_forest();
  AgsmcGuidance agsmc(AgsmcParams{}, f.scenario.guidance_model);
  SinusoidalDisturbance disturbance = SinusoidalDisturbance::paper();
  const RunResult run = simulate(f.scenario.sim, agsmc, disturbance);
  std::printf("agsmc: %s (%s), min clearance %.3f m, flight %.1f s, rms tracking %.4f m\n",
              to_string(run.status), run.reason.c_str(), run.metrics.min_clearance_m,
              run.metrics.flight_time_s, run.metrics.rms_tracking_error_m);
  EXPECT_EQ(run.status, MissionStatus::Completed) << run.reason;
  EXPECT_EQ(run.metrics.waypoints_reached, f.result.sequence.size());
  EXPECT_GE(run.metrics.min_clearance_m, f.scenario.sim.environment.safety_clearance);
}

TEST(Forest, UnsupervisedFlightIsReportedWhateverHappens) {
  const PlannedForest& f = planned_forest();
  UnsupervisedGuidance unsupervised;
  SinusoidalDisturbance disturbance = SinusoidalDisturbance::paper();
  const RunResult run = simulate(f.scenario.sim, unsupervised, disturbance);
  std::printf("unsupervised: %s (%s), min clearance %.3f m, flight %.1f s, rms tracking %.4f m\n",
              to_string(run.status), run.reason.c_str(), run.metrics.min_clearance_m,
              run.metrics.flight_time_s, run.metrics.rms_tracking_error_m);
  // Whatever the outcome, the run reports its clearance and a status.
  EXPECT_TRUE(std::isfinite(run.metrics.min_clearance_m));
  EXPECT_FALSE(run.reason.empty());
}

TEST(Forest, TheMissionFileLoadsBackWithTheSameWaypointsAndEnvironment) {
  const PlannedForest& f = planned_forest();
  const std::string yaml = mission_scenario_yaml(f.scenario, f.result);
  const scenario::Scenario mission = scenario::parse_scenario(yaml, "mission.yaml");
  EXPECT_FALSE(has_places(mission));
  ASSERT_EQ(mission.sim.waypoints.size(), f.scenario.sim.waypoints.size());
  for (std::size_t k = 0; k < mission.sim.waypoints.size(); ++k) {
    EXPECT_EQ(mission.sim.waypoints[k].position_g, f.scenario.sim.waypoints[k].position_g);
    EXPECT_EQ(mission.sim.waypoints[k].heading, f.scenario.sim.waypoints[k].heading);
  }
  EXPECT_EQ(mission.sim.environment.obstacles.size(), f.scenario.sim.environment.obstacles.size());
  EXPECT_EQ(mission.sim.environment.vehicle_radius, f.scenario.sim.environment.vehicle_radius);
  EXPECT_EQ(mission.sim.end.mode, EndCondition::Mode::AfterLastWaypoint);
}

TEST(Forest, PrepareScenarioPlansBeforeTheRun) {
  scenario::Scenario scenario = forest();
  EXPECT_TRUE(scenario.sim.waypoints.empty());
  cli::prepare_scenario(scenario);
  EXPECT_EQ(scenario.sim.waypoints.size(), planned_forest().result.sequence.size());
  for (std::size_t k = 0; k < scenario.sim.waypoints.size(); ++k)
    EXPECT_EQ(scenario.sim.waypoints[k].position_g,
              planned_forest().scenario.sim.waypoints[k].position_g);  // same seed, same plan
}

std::string config_error(const std::string& yaml) {
  try {
    scenario::Scenario s = scenario::parse_scenario(yaml, "bad.yaml");
    cli::prepare_scenario(s);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioPlaces, BadInputIsAConfigErrorNamingTheKey) {
  const std::string head =
      "simulation: {end: after_last_waypoint}\n"
      "environment:\n  bounds: {min: [-1, -1, 0], max: [5, 5, 3]}\n"
      "  obstacles:\n    - {type: box, min: [1, 1, 0], max: [2, 2, 3]}\n";
  EXPECT_NE(config_error(head + "places: {list: [[3, 3, 1, 0]], mission_file: x.plan}\n")
                .find("not both"),
            std::string::npos);
  EXPECT_NE(
      config_error(head + "waypoints: {list: [[3, 3, 1, 0]]}\nplaces: {list: [[3, 4, 1, 0]]}\n")
          .find("both waypoints.list and places"),
      std::string::npos);
  const std::string inside =
      config_error(head + "places: {list: [{name: P, position: [1.5, 1.5, 1]}]}\n");
  EXPECT_NE(inside.find("bad.yaml"), std::string::npos) << inside;
  EXPECT_NE(inside.find("place 1 'P'"), std::string::npos) << inside;
  EXPECT_NE(inside.find("inside obstacle 0"), std::string::npos) << inside;
  const std::string unknown =
      config_error(head + "places: {list: [[3, 3, 1, 0]]}\nplanning: {planer: rrt_star}\n");
  EXPECT_NE(unknown.find("bad.yaml:7"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("planning.planer"), std::string::npos) << unknown;
  EXPECT_NE(config_error(head + "places: {list: [[3, 3, 1, 0]], final: Z}\n").find("places.final"),
            std::string::npos);
  EXPECT_NE(config_error(head + "places: {mission_file: missing.plan}\n").find("missing.plan"),
            std::string::npos);
}

// A place heading of 1e308 was accepted and `wayguide plan` wrote NaN into the WPL it exported.
TEST(ScenarioPlaces, AHeadingPastAMillionRadiansIsRefusedWithThePlace) {
  const std::string head =
      "simulation: {end: after_last_waypoint}\n"
      "environment:\n  bounds: {min: [-1, -1, 0], max: [5, 5, 3]}\n";
  const std::string listed = config_error(head + "places: {list: [[3, 3, 1, 1e308]]}\n");
  EXPECT_NE(listed.find("places.list[0][3]: a heading of 1e+308 rad is past the"),
            std::string::npos)
      << listed;
  const std::string named =
      config_error(head + "places: {list: [{name: P, position: [3, 3, 1], heading: -2e6}]}\n");
  EXPECT_NE(named.find("heading: a heading of -2e+06 rad"), std::string::npos) << named;
}

}  // namespace
}  // namespace wayguide::planners
