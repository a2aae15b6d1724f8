// Fail closed on mission input: duplicate JSON keys in a .plan, a place far from home
// (ArduPilot's 0/0 placeholder), too many places or waypoints. Each is a clear error naming the
// file and the item, well within a second, before anything is planned.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <utility>

#include "wayguide/planners/plan.hpp"
#include "wayguide/planners/scenario_planning.hpp"
#include "wayguide/scenario/mission_file.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide::planners {

using scenario::parse_qgc_plan;
using scenario::parse_qgc_wpl;
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// A plan with one waypoint near home and one at `lat`, `lon`.
std::string plan_with(double lat, double lon, double home_lat = 47.397742,
                      double home_lon = 8.545594) {
  return R"({
  "fileType": "Plan",
  "mission": {
    "items": [
      {"command": 16, "doJumpId": 1, "frame": 3,
       "params": [0, 0, 0, 0, 47.398742, 8.545594, 10], "type": "SimpleItem"},
      {"command": 16, "doJumpId": 2, "frame": 3,
       "params": [0, 0, 0, 0, )" +
         std::to_string(lat) + ", " + std::to_string(lon) + R"(, 10], "type": "SimpleItem"}
    ],
    "plannedHomePosition": [)" +
         std::to_string(home_lat) + ", " + std::to_string(home_lon) + R"(, 488.0]
  }
})";
}

template <typename F>
std::string error_of(F&& f) {
  const auto start = Clock::now();
  std::string what;
  try {
    f();
  } catch (const std::exception& e) {
    what = e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 1.0);
  return what;
}

void expect_match(const std::string& what, const std::string& pattern) {
  EXPECT_TRUE(std::regex_search(what, std::regex(pattern))) << what << "\n  expected: " << pattern;
}

TEST(MissionLimits, ArduPilotsZeroZeroPlaceholderIsAnErrorNamingTheItem) {
  const std::string what = error_of([] { (void)parse_qgc_plan(plan_with(0, 0), "far.plan"); });
  expect_match(what, R"(^far\.plan: mission\.items\[1\]: latitude 0, longitude 0 lies \d+ m )"
                     R"(from home, more than the limit of 50000 m \(limits\.max_place_distance)");
  expect_match(what, "ArduPilot's placeholder");
}

// East and north at home wrap past a quarter of the Earth: the antipode of home had neither, and
// passed the distance limit as if it were home. The chord through the Earth cannot wrap.
TEST(MissionLimits, TheAntipodeOfHomeAndTheFarSideOfTheEarthAreRefused) {
  for (const auto& [lat, lon] :
       {std::pair{-47.397742, -171.454406}, std::pair{-47.0, -170.0}, std::pair{0.0, -90.0}}) {
    const std::string what =
        error_of([&] { (void)parse_qgc_plan(plan_with(lat, lon), "antipode.plan"); });
    expect_match(what, R"(^antipode\.plan: mission\.items\[1\]: latitude -?[0-9.]+, longitude )"
                       R"(-?[0-9.]+ lies \d+ m from home, more than the limit of 50000 m)");
  }
  // At the poles: home 1.1 km from the north pole, a waypoint across it (2.2 km away) flies;
  // one near the south pole is refused.
  const auto wpl = [](const std::string& waypoint) {
    return "QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t89.99\t0\t10\t1\n1\t0\t3\t16\t0\t0\t0\t0\t" +
           waypoint + "\t10\t1\n";
  };
  const scenario::GroundStationMission across = parse_qgc_wpl(wpl("89.99\t180"), "pole.waypoints");
  ASSERT_EQ(across.places.size(), 1u);
  // 0.02° of latitude near the pole: 111.69 km per degree on the WGS-84 ellipsoid.
  EXPECT_NEAR(across.places[0].pose.position_g.head<2>().norm(), 2234.0, 2.0);
  const std::string what =
      error_of([&] { (void)parse_qgc_wpl(wpl("-89.99\t0"), "poles.waypoints"); });
  expect_match(what, R"(^poles\.waypoints:3: latitude -89\.99, longitude 0 lies \d+ m from home)");
}

TEST(MissionLimits, AHomeAtZeroZeroIsNamedAsThePlaceholder) {
  const std::string wpl =
      "QGC WPL 110\n"
      "0\t1\t0\t16\t0\t0\t0\t0\t0\t0\t0\t1\n"
      "1\t0\t3\t16\t0\t0\t0\t0\t47.397742\t8.545594\t10\t1\n";
  const std::string what = error_of([&] { (void)parse_qgc_wpl(wpl, "home.txt"); });
  expect_match(what, R"(^home\.txt:3: latitude 47\.397742, longitude 8\.545594 lies \d+ m from )"
                     R"(home, .*the home position is 0/0)");
}

TEST(MissionLimits, TheDistanceLimitCanBeRaised) {
  // About 1.7 km north of home: within 50 km; 6 000 km away only with a raised limit.
  EXPECT_EQ(parse_qgc_plan(plan_with(47.412742, 8.545594), "near.plan").places.size(), 2u);
  EXPECT_NE(error_of([] { (void)parse_qgc_plan(plan_with(47.412742, 8.545594), "p", 1000.0); }),
            "");
  const scenario::GroundStationMission far = parse_qgc_plan(plan_with(0, 0), "far.plan", 1e7);
  // Thousands of kilometres east and north, and still 10 m above home: heights are heights
  // above home, not ENU's up (which put this point 7,651 km below the ground).
  EXPECT_GT(far.places.back().pose.position_g.norm(), 4e6);
  EXPECT_EQ(far.places.back().pose.position_g.z(), 10.0);
}

TEST(MissionLimits, ADuplicateJsonKeyIsAnErrorWithBothLines) {
  std::string text = plan_with(47.398742, 8.546594);
  const std::string first = R"("command": 16, "doJumpId": 2)";
  const auto pos = text.find(first);
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, first.size(), "\"command\": 16, \"doJumpId\": 2,\n       \"command\": 22");
  const std::string what = error_of([&] { (void)parse_qgc_plan(text, "dup.plan"); });
  EXPECT_EQ(what,
            "dup.plan:8: mission.items[1].command: duplicate key (first at line 7); a key may "
            "appear only once in an object");
  // A top-level duplicate, on one line.
  const std::string top = error_of(
      [] { (void)parse_qgc_plan(R"({"fileType": "Plan", "fileType": "Plan"})", "top.plan"); });
  EXPECT_EQ(top.rfind("top.plan:1: fileType: duplicate key (first at line 1)", 0), 0u) << top;
  // Equal keys in different objects are fine.
  EXPECT_NO_THROW((void)parse_qgc_plan(plan_with(47.398742, 8.546594), "ok.plan"));
}

TEST(MissionLimits, SplittingIntoTooManyWaypointsIsAnErrorBeforeAnyIsMade) {
  Waypoint start;
  SequenceWaypoint far;
  far.waypoint.position_g = Vector3(1e9, 0, 1);  // a billion 1 m steps
  const std::string what =
      error_of([&] { (void)split_long_steps(start, {far}, 1.0, 0.5, 100000); });
  expect_match(what, R"(splits into 1e\+09 waypoints .*more than limits\.max_waypoints = 100000)");
  EXPECT_EQ(split_long_steps(start, {far}, 0.0, 0.0, 100000).size(), 1u);
}

// The scenario side: a place list or a mission file, read through the scenario's limits.
std::string scenario_error(const std::string& yaml, const std::string& file = "bad.yaml") {
  return error_of([&] {
    const scenario::Scenario s = scenario::parse_scenario(yaml, file);
    PlanOptions options;
    (void)problem_from_scenario(s, options);
  });
}

TEST(ScenarioPlacesLimits, APlaceFarFromTheStartNamesTheItem) {
  const std::string head = "simulation: {end: after_last_waypoint}\n";
  expect_match(
      scenario_error(head + "places:\n  list:\n    - [3, 3, 1, 0]\n    - [1e7, 0, 1, 0]\n"),
      R"(^bad\.yaml:5: places\.list\[1\]: 1e\+07 m from the start, more than )"
      R"(limits\.max_place_distance = 50000 m)");
  EXPECT_EQ(scenario_error(head + "places: {list: [[1e5, 0, 1, 0]]}\n"
                                  "limits: {max_place_distance: 2e5}\n"),
            "");
  expect_match(scenario_error(head + "places: {list: [[1, 0, 1, 0], [2, 0, 1, 0], [3, 0, 1, 0]]}\n"
                                     "limits: {max_places: 2}\n"),
               R"(places\.list: 3 places, more than limits\.max_places = 2)");
}

TEST(ScenarioPlacesLimits, AMissionFileAtZeroZeroIsAConfigErrorNamingTheKeyAndTheItem) {
  const fs::path dir =
      fs::temp_directory_path() / ("wayguide_mission_limits_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "zero.plan") << plan_with(0, 0);
  const std::string what =
      scenario_error("simulation: {end: after_last_waypoint}\nplaces: {mission_file: zero.plan}\n",
                     (dir / "s.yaml").string());
  expect_match(what, R"(s\.yaml:2: places\.mission_file: .*zero\.plan: mission\.items\[1\]: )"
                     R"(latitude 0, longitude 0 .*placeholder)");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wayguide::planners
