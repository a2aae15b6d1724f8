#include <gtest/gtest.h>

#include "wayguide/planners/clearance.hpp"
#include "wayguide/planners/plan.hpp"

namespace wayguide::planners {
namespace {

// A wall between the start and the far places: every path must go round one of its ends.
PlanProblem wall_problem() {
  PlanProblem p;
  p.environment.bounds = std::make_pair(Vector3(-1, -4, 0), Vector3(7, 4, 3));
  p.environment.obstacles.push_back(BoxObstacle{Vector3(2, -3, 0), Vector3(2.5, 3, 3)});
  p.environment.obstacles.push_back(CylinderObstacle{Eigen::Vector2d(5, 2), 0.3, 0, 3});
  p.environment.vehicle_radius = 0.2;
  p.environment.safety_clearance = 0.1;
  p.start.position_g = Vector3(0, 0, 1);
  p.places = {{"near", {Vector3(0, 2, 1.5), 0.3}},
              {"far", {Vector3(5, 0, 1), -1.0}},
              {"corner", {Vector3(6, 3, 2), 2.0}}};
  return p;
}

PlanOptions fast_options() {
  PlanOptions o;
  o.connector.roadmap_samples = 400;
  o.connector.max_roadmap_samples = 3200;
  o.connector.iterations_per_pair = 1500;
  return o;
}

void expect_collision_free(const PlanProblem& problem, const PlanResult& r, double required) {
  Vector3 from = problem.start.position_g;
  for (const SequenceWaypoint& w : r.sequence) {
    EXPECT_GE(segment_clearance(problem.environment, from, w.waypoint.position_g, 1e-4),
              required - 2e-3)
        << "segment to (" << w.waypoint.position_g.transpose() << ")";
    from = w.waypoint.position_g;
  }
}

TEST(PlanMission, ConnectsRoundAWallAndVisitsEveryPlaceOnce) {
  const PlanProblem problem = wall_problem();
  const PlanOptions options = fast_options();
  const PlanResult r = plan_mission(problem, options);
  ASSERT_EQ(r.order.size(), 3u);
  std::vector<std::size_t> sorted = r.order;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_TRUE(r.exact);
  EXPECT_EQ(r.order.front(), 0u);  // the near place first: the far side is one trip
  // The wall forces a bend: a detour over the straight lines, and a waypoint that is no place.
  EXPECT_GT(r.sequence.size(), 3u);
  EXPECT_TRUE(std::any_of(r.legs.begin(), r.legs.end(),
                          [](const Leg& leg) { return leg.path.size() > 2; }));
  EXPECT_GT(r.total_length, r.straight_length_in_order + 0.1);
  EXPECT_GE(r.straight_length_in_order, r.straight_lower_bound - 1e-12);
  EXPECT_GE(r.min_segment_clearance, r.required_clearance - options.connector.resolution);
  expect_collision_free(problem, r,
                        problem.environment.safety_clearance + options.connector.path_margin);
  // Places end their legs with their own headings.
  for (const SequenceWaypoint& w : r.sequence)
    if (w.place) EXPECT_EQ(w.waypoint.heading, problem.places[*w.place].pose.heading);
  EXPECT_EQ(r.sequence.back().place, r.order.back());
}

TEST(PlanMission, TheSameSeedGivesTheSamePlan) {
  const PlanProblem problem = wall_problem();
  PlanOptions options = fast_options();
  options.seed = 17;
  const PlanResult a = plan_mission(problem, options);
  const PlanResult b = plan_mission(problem, options);
  ASSERT_EQ(a.sequence.size(), b.sequence.size());
  for (std::size_t k = 0; k < a.sequence.size(); ++k) {
    EXPECT_EQ(a.sequence[k].waypoint.position_g, b.sequence[k].waypoint.position_g);
    EXPECT_EQ(a.sequence[k].waypoint.heading, b.sequence[k].waypoint.heading);
  }
  EXPECT_EQ(a.total_length, b.total_length);
  EXPECT_EQ(a.roadmap_milestones, b.roadmap_milestones);
}

TEST(PlanMission, EverySingleQueryPlannerConnectsTheWall) {
  for (PlannerKind kind :
       {PlannerKind::RrtStar, PlannerKind::InformedRrtStar, PlannerKind::BitStar}) {
    const PlanProblem problem = wall_problem();
    PlanOptions options = fast_options();
    options.connector.planner = kind;
    const PlanResult r = plan_mission(problem, options);
    EXPECT_EQ(r.order.size(), 3u) << to_string(kind);
    EXPECT_EQ(r.planner, to_string(kind));
    expect_collision_free(problem, r,
                          problem.environment.safety_clearance + options.connector.path_margin);
  }
}

TEST(TrackableSequence, TravelDirectionFacesAlongTheArrivingSegment) {
  PlanProblem problem;
  problem.start.position_g = Vector3::Zero();
  problem.places = {{"a", {Vector3(2, 2, 1), 0.7}}};
  Leg leg;
  leg.path = {Vector3::Zero(), Vector3(2, 0, 1), Vector3(2, 2, 1)};
  const auto travel = trackable_sequence(problem, {0}, {leg}, IntermediateHeading::TravelDirection);
  ASSERT_EQ(travel.size(), 2u);
  EXPECT_NEAR(travel[0].waypoint.heading, 0.0, 1e-12);  // along +x
  EXPECT_FALSE(travel[0].place.has_value());
  EXPECT_EQ(travel[1].waypoint.heading, 0.7);
  const auto hold = trackable_sequence(problem, {0}, {leg}, IntermediateHeading::NextPlace);
  EXPECT_EQ(hold[0].waypoint.heading, 0.7);
}

TEST(SplitLongSteps, KeepsStepsAndTurnsWithinTheLimitsOnTheSameSegments) {
  Waypoint start;
  SequenceWaypoint a;
  a.waypoint.position_g = Vector3(2.5, 0, 0);
  a.waypoint.heading = 3.0;
  a.place = 0;
  const auto out = split_long_steps(start, {a}, 1.0, 0.5);
  ASSERT_EQ(out.size(), 6u);  // the turn of 3 rad needs six parts, the 2.5 m three
  Waypoint previous = start;
  for (const SequenceWaypoint& w : out) {
    EXPECT_LE((w.waypoint.position_g - previous.position_g).norm(), 1.0 + 1e-12);
    EXPECT_LE(std::abs(w.waypoint.heading - previous.heading), 0.5 + 1e-12);
    EXPECT_NEAR(w.waypoint.position_g.y(), 0.0, 1e-15);  // on the segment
    previous = w.waypoint;
  }
  EXPECT_EQ(out.back().place, 0u);
  EXPECT_FALSE(out.front().place.has_value());
  EXPECT_EQ(split_long_steps(start, {a}, 0.0, 0.0).size(), 1u);
}

std::string error_of(const PlanProblem& problem, const PlanOptions& options) {
  try {
    plan_mission(problem, options);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(PlanMission, RejectsAPlaceInsideAnObstacleNamingIt) {
  PlanProblem problem = wall_problem();
  problem.places[1].pose.position_g = Vector3(2.2, 0, 1);
  const std::string e = error_of(problem, fast_options());
  EXPECT_NE(e.find("place 2 'far'"), std::string::npos) << e;
  EXPECT_NE(e.find("inside obstacle 0 (box)"), std::string::npos) << e;
}

TEST(PlanMission, RejectsAPlaceTooNearAnObstacleWithTheRequiredDistance) {
  PlanProblem problem = wall_problem();
  problem.places[2].pose.position_g = Vector3(5, 2.45, 1);  // 0.15 m from the cylinder
  const std::string e = error_of(problem, fast_options());
  EXPECT_NE(e.find("place 3 'corner'"), std::string::npos) << e;
  EXPECT_NE(e.find("needs at least 0.45 m"), std::string::npos) << e;
}

TEST(PlanMission, RejectsAPlaceOutsideTheBounds) {
  PlanProblem problem = wall_problem();
  problem.places[0].pose.position_g = Vector3(0, 5, 1);
  const std::string e = error_of(problem, fast_options());
  EXPECT_NE(e.find("place 1 'near'"), std::string::npos) << e;
  EXPECT_NE(e.find("outside environment.bounds"), std::string::npos) << e;
}

TEST(PlanMission, RejectsOverlappingPlacesAndDuplicateNames) {
  PlanProblem problem = wall_problem();
  problem.places[2].pose.position_g = problem.places[1].pose.position_g + Vector3(0.1, 0, 0);
  EXPECT_NE(error_of(problem, fast_options()).find("overlaps place 2"), std::string::npos);
  problem = wall_problem();
  problem.places[2].name = "near";
  EXPECT_NE(error_of(problem, fast_options()).find("same name"), std::string::npos);
}

TEST(PlanMission, AWalledInPlaceIsUnreachableAndNamed) {
  PlanProblem problem = wall_problem();
  // A closed room of six slabs round (5, -2, 1.5).
  auto& obstacles = problem.environment.obstacles;
  obstacles.push_back(BoxObstacle{Vector3(3.8, -3.2, 0), Vector3(6.2, -0.8, 0.3)});
  obstacles.push_back(BoxObstacle{Vector3(3.8, -3.2, 2.7), Vector3(6.2, -0.8, 3.0)});
  obstacles.push_back(BoxObstacle{Vector3(3.8, -3.2, 0), Vector3(4.0, -0.8, 3.0)});
  obstacles.push_back(BoxObstacle{Vector3(6.0, -3.2, 0), Vector3(6.2, -0.8, 3.0)});
  obstacles.push_back(BoxObstacle{Vector3(3.8, -3.2, 0), Vector3(6.2, -3.0, 3.0)});
  obstacles.push_back(BoxObstacle{Vector3(3.8, -1.0, 0), Vector3(6.2, -0.8, 3.0)});
  problem.places[1].pose.position_g = Vector3(5, -2, 1.5);
  PlanOptions options = fast_options();
  options.connector.max_roadmap_samples = 800;
  try {
    plan_mission(problem, options);
    FAIL() << "expected an UnreachableError";
  } catch (const UnreachableError& e) {
    EXPECT_NE(std::string(e.what()).find("place 2 'far'"), std::string::npos) << e.what();
  }
}

TEST(PlanMission, HonoursAFixedFinalPlace) {
  PlanProblem problem = wall_problem();
  problem.final_place = 0;  // "near", which the free order visits first
  const PlanResult r = plan_mission(problem, fast_options());
  EXPECT_EQ(r.order.back(), 0u);
  EXPECT_EQ(r.sequence.back().place, 0u);
}

}  // namespace
}  // namespace wayguide::planners
