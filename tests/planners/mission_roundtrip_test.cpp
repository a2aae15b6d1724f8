// A planned sequence written as ground-station missions (the mission files of the scenario
// layer) and read back.
#include <gtest/gtest.h>

#include "wayguide/planners/plan.hpp"
#include "wayguide/scenario/mission_file.hpp"

namespace wayguide::planners {
namespace {

// `wayguide plan` writes the planned sequence for QGroundControl: read back as a mission, the
// .plan and the WPL file give the same waypoints, in the same order, to 1e-6 m.
TEST(PlanMission, PlannedSequenceRoundTripsThroughPlanAndWpl) {
  PlanProblem problem;
  problem.environment.bounds = std::make_pair(Vector3(-1, -4, 0), Vector3(7, 4, 3));
  problem.environment.obstacles.push_back(BoxObstacle{Vector3(2, -3, 0), Vector3(2.5, 3, 3)});
  problem.environment.vehicle_radius = 0.2;
  problem.environment.safety_clearance = 0.1;
  problem.start.position_g = Vector3(0, 0, 1);
  problem.places = {{"near", {Vector3(0, 2, 1.5), 0.3}}, {"far", {Vector3(5, 0, 1), -1.0}}};
  PlanOptions options;
  const PlanResult r = plan_mission(problem, options);
  const std::vector<Waypoint> planned = r.waypoints();
  ASSERT_GT(planned.size(), 3u);
  const scenario::GroundStationMission plan =
      scenario::parse_qgc_plan(scenario::write_qgc_plan(problem.home, planned), "mission.plan", 5e4,
                               100000, scenario::MissionReading::Flight);
  const scenario::GroundStationMission wpl =
      scenario::parse_qgc_wpl(scenario::write_qgc_wpl(problem.home, planned), "mission.waypoints",
                              5e4, 100000, scenario::MissionReading::Flight);
  for (const scenario::GroundStationMission* m : {&plan, &wpl}) {
    ASSERT_EQ(m->sequence.size(), planned.size());
    for (std::size_t i = 0; i < planned.size(); ++i)
      EXPECT_LE((m->sequence[i].position_g - planned[i].position_g).norm(), 1e-6) << i;
  }
}

}  // namespace
}  // namespace wayguide::planners
