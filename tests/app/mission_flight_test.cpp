// Missions flown as missions (`waypoints.from_mission`): every item in file order, at the plan's
// speeds, with holds, takeoff, land, return to launch, loops and revisits; each kind of bad
// input a clear message, once; and the acceptance flight of docs/missions.md.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <string>

#include "commands.hpp"
#include "test_files.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/scenario/mission_file.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide::app {

using scenario::parse_scenario;
using scenario::read_mission_file;
using scenario::Scenario;
namespace {

const std::filesystem::path kMissions = std::filesystem::path(WAYGUIDE_TEST_DATA_DIR) / "missions";

// A scenario that flies `mission` and sets nothing else (but `extra`).
Scenario mission_scenario(const std::filesystem::path& mission, const std::string& extra = "") {
  return parse_scenario("waypoints:\n  from_mission: " + mission.string() + "\n" + extra,
                        "mission.yaml");
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A WPL mission from its item lines (home first, at the PX4 home).
std::filesystem::path write_wpl(const testing::TempDir& dir, const std::string& items) {
  const std::filesystem::path path = dir.path() / "m.waypoints";
  std::ofstream(path) << "QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t47.397742\t8.545594\t488\t1\n"
                      << items;
  return path;
}

std::string wpl_item(int index, int frame, int command, const std::string& p1_to_alt) {
  return std::to_string(index) + "\t0\t" + std::to_string(frame) + "\t" + std::to_string(command) +
         "\t" + p1_to_alt + "\t1\n";
}

TEST(FromMission, Px4BoxIsFlownInFileOrderAndCloses) {
  const Scenario sc = mission_scenario(kMissions / "px4" / "MC_mission_box.plan");
  // Takeoff, the four corners in order (wp2..wp5), land: six waypoints, none split.
  ASSERT_EQ(sc.sim.waypoints.size(), 6u);
  const auto& w = sc.sim.waypoints;
  EXPECT_NEAR(w[0].position_g.z(), 5.0, 1e-12);                         // takeoff to 5 m above home
  EXPECT_NEAR(w[1].position_g.y() - w[0].position_g.y(), 14.85, 0.1);   // wp2: 15 m north
  EXPECT_NEAR(w[2].position_g.x() - w[1].position_g.x(), -19.0, 0.05);  // wp3: 19 m west
  EXPECT_NEAR(w[3].position_g.y(), w[0].position_g.y(), 0.01);          // wp4: back south
  EXPECT_NEAR(w[4].position_g.x(), w[0].position_g.x(), 0.01);          // wp5 closes the box
  EXPECT_EQ(w[5].position_g.z(), 0.0);                                  // land at home's height
  for (int i = 1; i <= 4; ++i) EXPECT_EQ(w[static_cast<std::size_t>(i)].position_g.z(), 10.0);
  // The plan's hover speed is the reference's limit; the flight ends after the last item.
  EXPECT_EQ(sc.sim.reference.max_speed, 5.0);
  EXPECT_EQ(sc.sim.end.mode, EndCondition::Mode::AfterLastWaypoint);
  EXPECT_TRUE(sc.warnings.empty());

  const RunResult r = run_guidance(sc, "agsmc", cli::make_registry());
  EXPECT_EQ(to_string(r.status), std::string("completed")) << r.reason;
  EXPECT_EQ(r.metrics.waypoints_reached, 6u);
  for (std::size_t i = 1; i < r.metrics.waypoint_reach_time_s.size(); ++i)
    EXPECT_LE(r.metrics.waypoint_reach_time_s[i - 1], r.metrics.waypoint_reach_time_s[i]);
}

// The acceptance flight: a few-hundred-metre QGC mission with takeoff and four corners, flown
// with waypoints.from_mission and no other setting.
TEST(FromMission, SquareMissionIsFlownInOrderAtThePlansSpeed) {
  const Scenario sc = mission_scenario(kMissions / "square_100m.plan");
  ASSERT_EQ(sc.sim.waypoints.size(), 5u) << "no leg is split";
  const RunResult r = run_guidance(sc, "agsmc", cli::make_registry());
  ASSERT_EQ(to_string(r.status), std::string("completed")) << r.reason;
  ASSERT_EQ(r.metrics.waypoints_reached, 5u);
  double length = 0.0;
  Vector3 here = Vector3::Zero();
  for (const Waypoint& w : sc.sim.waypoints) {
    length += (w.position_g - here).norm();
    here = w.position_g;
  }
  EXPECT_NEAR(length, 420.0, 1.0);
  const double mean_speed = length / r.metrics.waypoint_reach_time_s.back();
  EXPECT_GE(mean_speed, 3.0) << "flown at 5 m/s hover speed";
  EXPECT_EQ(r.metrics.rotor_saturation_steps, 0u);
  // Within the vehicle's tilt: a 2 m/s² reference asks for 0.2 rad; the loop adds little.
  EXPECT_LT(r.metrics.max_tilt_rad, 0.35);
  for (std::size_t i = 1; i < 5; ++i)
    EXPECT_LT(r.metrics.waypoint_reach_time_s[i - 1], r.metrics.waypoint_reach_time_s[i]);
}

TEST(FromMission, SurveyTransectsAreFlownAndCamerasNamedOnce) {
  const Scenario sc =
      mission_scenario(kMissions / "mavsdk" / "qgroundcontrol_sample_with_survey.plan");
  EXPECT_EQ(sc.sim.waypoints.size(), 8u);  // the 8 NAV_WAYPOINT items QGC stored for the survey
  std::string all;
  for (const std::string& w : sc.warnings) all += w + "\n";
  EXPECT_EQ(count(all, "MAV_CMD 206 (DO_SET_CAM_TRIGG_DIST) not flown"), 1u) << all;
  EXPECT_EQ(count(all, "MAV_CMD 530 (SET_CAMERA_MODE) not flown"), 1u) << all;
  EXPECT_EQ(count(all, "complex item 'survey': the 12 items"), 1u) << all;
  // As places to visit, the survey-only plan says what it left out.
  const std::string places = error_of([] {
    (void)read_mission_file(
        (kMissions / "mavsdk" / "qgroundcontrol_sample_with_survey.plan").string());
  });
  EXPECT_NE(places.find("no waypoint"), std::string::npos) << places;
  EXPECT_NE(places.find("survey"), std::string::npos) << places;
}

TEST(FromMission, ItemKindsBecomeWaypointsWithSpeedsAndHolds) {
  testing::TempDir dir("mission-kinds");
  const auto path =
      write_wpl(dir, wpl_item(1, 3, 22, "0\t0\t0\t0\t0\t0\t20") +                     // takeoff
                         wpl_item(2, 3, 16, "4\t0\t0\t0\t47.398742\t8.545594\t20") +  // hold 4 s
                         wpl_item(3, 2, 178, "1\t3\t-1\t0\t0\t0\t0") +                // 3 m/s
                         wpl_item(4, 3, 19, "6\t0\t0\t0\t47.398742\t8.546594\t30") +  // loiter 6 s
                         wpl_item(5, 3, 16, "0\t0\t0\t0\t47.397742\t8.545594\t20") +  // revisit
                         wpl_item(6, 3, 20, "0\t0\t0\t0\t0\t0\t0"));                  // RTL
  const Scenario sc = mission_scenario(path);
  const auto& w = sc.sim.waypoints;
  ASSERT_EQ(w.size(), 6u);  // takeoff, wp, loiter, revisit, RTL (above home, then home)
  EXPECT_EQ(w[0].position_g, Vector3(0, 0, 20));  // 0/0 takeoff: straight up from home
  EXPECT_EQ(w[1].hold_time, 4.0);
  EXPECT_TRUE(std::isnan(w[1].speed));  // a WPL file has no hover speed: the reference's
  EXPECT_EQ(w[2].speed, 3.0);           // DO_CHANGE_SPEED applies from the next leg on
  EXPECT_EQ(w[2].hold_time, 6.0);
  EXPECT_EQ(w[2].position_g.z(), 30.0);
  EXPECT_NEAR(w[3].position_g.norm(), 20.0, 1e-6);  // back above home
  EXPECT_EQ(w[4].position_g, Vector3(0, 0, 20));
  EXPECT_EQ(w[5].position_g, Vector3(0, 0, 0));
  // The 0/0 takeoff is ArduPilot's "here": said once, not refused.
  EXPECT_TRUE(sc.warnings.empty()) << sc.warnings.front();
}

TEST(FromMission, RelativeAltitudeIsHeightAboveHomeWithoutCurvatureDrop) {
  testing::TempDir dir("mission-height");
  // 10 km north at 20 m: ENU's up would be 20 − d²/2R ≈ 12.2 m.
  const auto path = write_wpl(dir, wpl_item(1, 3, 16, "0\t0\t0\t0\t47.487742\t8.545594\t20"));
  const Scenario sc = mission_scenario(path);
  ASSERT_EQ(sc.sim.waypoints.size(), 1u);
  EXPECT_EQ(sc.sim.waypoints[0].position_g.z(), 20.0);
  EXPECT_NEAR(sc.sim.waypoints[0].position_g.y(), 10008.0, 5.0);
}

TEST(FromMission, DoJumpLoopsAreUnrolledAndEndlessOnesRefused) {
  testing::TempDir dir("mission-jump");
  const std::string loop = wpl_item(1, 3, 16, "0\t0\t0\t0\t47.397742\t8.545594\t10") +
                           wpl_item(2, 3, 16, "0\t0\t0\t0\t47.397842\t8.545594\t10");
  const Scenario twice =
      mission_scenario(write_wpl(dir, loop + wpl_item(3, 2, 177, "1\t2\t0\t0\t0\t0\t0")));
  EXPECT_EQ(twice.sim.waypoints.size(), 6u);  // once, then two repeats
  EXPECT_EQ(twice.sim.waypoints[2].position_g, twice.sim.waypoints[0].position_g);
  const std::string forever = error_of([&] {
    mission_scenario(write_wpl(dir, loop + wpl_item(3, 2, 177, "1\t-1\t0\t0\t0\t0\t0")));
  });
  EXPECT_TRUE(std::regex_search(
      forever,
      std::regex(R"(mission\.yaml:\d+: waypoints\.from_mission: .*:5: DO_JUMP repeat count)")))
      << forever;
  const std::string nowhere = error_of(
      [&] { mission_scenario(write_wpl(dir, loop + wpl_item(3, 2, 177, "9\t1\t0\t0\t0\t0\t0"))); });
  EXPECT_NE(nowhere.find("DO_JUMP to item 9"), std::string::npos) << nowhere;
}

TEST(FromMission, BadInputGetsOneClearMessageEach) {
  testing::TempDir dir("mission-bad");
  // ArduPilot's 0/0 waypoint: flown from where the vehicle is, said once for both items.
  const Scenario placeholder =
      mission_scenario(write_wpl(dir, wpl_item(1, 3, 16, "0\t0\t0\t0\t47.397842\t8.545594\t10") +
                                          wpl_item(2, 3, 16, "0\t0\t0\t0\t0\t0\t15") +
                                          wpl_item(3, 3, 16, "0\t0\t0\t0\t0\t0\t20")));
  ASSERT_EQ(placeholder.warnings.size(), 1u);
  EXPECT_NE(placeholder.warnings[0].find("m.waypoints:4, "), std::string::npos);
  EXPECT_NE(placeholder.warnings[0].find("0/0, ArduPilot's placeholder"), std::string::npos);
  EXPECT_NEAR(placeholder.sim.waypoints[2].position_g.y(),
              placeholder.sim.waypoints[0].position_g.y(), 1e-9);
  EXPECT_EQ(placeholder.sim.waypoints[2].position_g.z(), 20.0);
  // An unknown command: named by number and name, once for two items.
  const Scenario unknown =
      mission_scenario(write_wpl(dir, wpl_item(1, 3, 16, "0\t0\t0\t0\t47.397842\t8.545594\t10") +
                                          wpl_item(2, 2, 4242, "0\t0\t0\t0\t0\t0\t0") +
                                          wpl_item(3, 2, 4242, "0\t0\t0\t0\t0\t0\t0") +
                                          wpl_item(4, 2, 183, "0\t0\t0\t0\t0\t0\t0")));
  ASSERT_EQ(unknown.warnings.size(), 2u);
  EXPECT_NE(unknown.warnings[0].find("MAV_CMD 4242 (unknown command) not flown"),
            std::string::npos);
  EXPECT_NE(unknown.warnings[1].find("MAV_CMD 183 (DO_SET_SERVO) not flown"), std::string::npos);
  // A home at 0/0: refused, naming the placeholder.
  std::ofstream(dir.path() / "home.waypoints")
      << "QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t0\t0\t0\t1\n"
      << wpl_item(1, 3, 16, "0\t0\t0\t0\t47.397742\t8.545594\t10");
  const std::string home = error_of([&] { mission_scenario(dir.path() / "home.waypoints"); });
  EXPECT_NE(home.find("the home position is 0/0"), std::string::npos) << home;
  // Too high: an absolute altitude typed as a relative one.
  const std::string high = error_of([&] {
    mission_scenario(write_wpl(dir, wpl_item(1, 3, 16, "0\t0\t0\t0\t47.397842\t8.545594\t8848")));
  });
  EXPECT_NE(high.find("limits.max_altitude = 5000 m"), std::string::npos) << high;
  // Both a list and a mission.
  const std::string both = error_of([&] {
    parse_scenario("waypoints:\n  list: [[0, 0, 1, 0]]\n  from_mission: x.plan\n", "b.yaml");
  });
  EXPECT_NE(both.find("not both"), std::string::npos) << both;
}

TEST(FromMission, NullTerrainAltitudeTakesQgcsAltitudeField) {
  testing::TempDir dir("mission-terrain");
  std::string plan = testing::read_file(kMissions / "square_100m.plan");
  // The second corner becomes a terrain-following item whose altitude QGC leaves null.
  const std::string corner = "\"doJumpId\": 3,";
  const std::size_t at = plan.find(corner);
  ASSERT_NE(at, std::string::npos);
  const std::size_t alt = plan.find("20\n", plan.find("\"params\"", at));
  plan.replace(alt, 2, "null");
  plan.replace(plan.find("\"Altitude\": 20", plan.rfind("{", at)), 14, "\"Altitude\": 35");
  std::ofstream(dir.path() / "t.plan") << plan;
  const Scenario sc = mission_scenario(dir.path() / "t.plan");
  ASSERT_EQ(sc.sim.waypoints.size(), 5u);
  EXPECT_EQ(sc.sim.waypoints[2].position_g.z(), 35.0);
  ASSERT_EQ(sc.warnings.size(), 1u);
  EXPECT_NE(sc.warnings[0].find("null altitude (terrain following)"), std::string::npos);
}

TEST(FromMission, LimitedReferenceOutsideTheVehicleIsRefused) {
  const std::string why = error_of([] {
    parse_scenario("reference: {max_acceleration: 10}\nwaypoints:\n  list: [[0, 0, 1, 0]]\n",
                   "fast.yaml");
  });
  EXPECT_NE(why.find("reference.max_acceleration = 10"), std::string::npos) << why;
}

}  // namespace
}  // namespace wayguide::app
