#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "wayguide/scenario/mission_file.hpp"

namespace wayguide::scenario {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kHomeLat = 47.397742, kHomeLon = 8.545594, kHomeAlt = 488.0;

// Local radii of curvature of WGS-84 at the home latitude, at ellipsoidal height h: metres per
// degree north ((M + h)) and east ((N + h) cos φ). Independent of the ECEF route the code takes.
double metres_per_degree_north(double height = kHomeAlt) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2 - f);
  const double s = std::sin(kHomeLat * kPi / 180.0);
  return (a * (1 - e2) / std::pow(1 - e2 * s * s, 1.5) + height) * kPi / 180.0;
}
double metres_per_degree_east(double height = kHomeAlt) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2 - f);
  const double s = std::sin(kHomeLat * kPi / 180.0);
  return (a / std::sqrt(1 - e2 * s * s) + height) * std::cos(kHomeLat * kPi / 180.0) * kPi / 180.0;
}

// A QGroundControl plan written from the format's documentation: a takeoff, two waypoints (the
// second with an empty yaw), a survey (complex item) and a return to launch.
const char* kPlan = R"({
  "fileType": "Plan",
  "geoFence": {"circles": [], "polygons": [], "version": 2},
  "groundStation": "QGroundControl",
  "mission": {
    "cruiseSpeed": 15,
    "firmwareType": 12,
    "hoverSpeed": 5,
    "items": [
      {"autoContinue": true, "command": 22, "doJumpId": 1, "frame": 3,
       "params": [0, 0, 0, null, 47.397742, 8.545594, 5], "type": "SimpleItem"},
      {"AMSLAltAboveTerrain": null, "Altitude": 10, "AltitudeMode": 1, "autoContinue": true,
       "command": 16, "doJumpId": 2, "frame": 3,
       "params": [0, 0, 0, 90, 47.398742, 8.545594, 10], "type": "SimpleItem"},
      {"autoContinue": true, "command": 16, "doJumpId": 3, "frame": 0,
       "params": [0, 0, 0, null, 47.397742, 8.547594, 500], "type": "SimpleItem"},
      {"type": "ComplexItem", "complexItemType": "survey", "version": 4},
      {"autoContinue": true, "command": 20, "doJumpId": 5, "frame": 2,
       "params": [0, 0, 0, 0, 0, 0, 0], "type": "SimpleItem"}
    ],
    "plannedHomePosition": [47.397742, 8.545594, 488.0],
    "vehicleType": 2,
    "version": 2
  },
  "rallyPoints": {"points": [], "version": 2},
  "version": 1
})";

TEST(QgcPlan, LoadsWaypointsToLocalEastNorthUp) {
  const GroundStationMission m = parse_qgc_plan(kPlan, "test.plan");
  EXPECT_DOUBLE_EQ(m.home.latitude_deg, kHomeLat);
  EXPECT_DOUBLE_EQ(m.home.altitude_m, kHomeAlt);
  ASSERT_EQ(m.places.size(), 2u);
  // 0.001° north, 10 m above home.
  const Vector3 p1 = m.places[0].pose.position_g;
  EXPECT_NEAR(p1.x(), 0.0, 1e-6);
  EXPECT_NEAR(p1.y(), 0.001 * metres_per_degree_north(), 0.01);
  EXPECT_NEAR(p1.z(), 10.0, 0.01);
  EXPECT_NEAR(m.places[0].pose.heading, 0.0, 1e-12);  // yaw 90° (east) is ψ = 0
  EXPECT_EQ(m.places[0].name, "wp2");
  // 0.002° east, 500 m above mean sea level = 12 m above home; empty yaw keeps the heading.
  const Vector3 p2 = m.places[1].pose.position_g;
  EXPECT_NEAR(p2.x(), 0.002 * metres_per_degree_east(), 0.01);
  EXPECT_NEAR(p2.y(), 0.0, 0.01);
  EXPECT_NEAR(p2.z(), 12.0, 0.01);
  EXPECT_NEAR(m.places[1].pose.heading, 0.0, 1e-12);
  // The takeoff, the survey and the return to launch are left out, each with a warning.
  ASSERT_EQ(m.warnings.size(), 3u);
  EXPECT_NE(m.warnings[0].find("NAV_TAKEOFF"), std::string::npos);
  EXPECT_NE(m.warnings[1].find("survey"), std::string::npos);
  EXPECT_NE(m.warnings[2].find("NAV_RETURN_TO_LAUNCH"), std::string::npos);
}

TEST(QgcPlan, MalformedFilesNameTheItem) {
  EXPECT_THROW(parse_qgc_plan("{\"fileType\": \"Plan\",", "bad.plan"), MissionFileError);
  EXPECT_THROW(parse_qgc_plan("{\"fileType\": \"Survey\"}", "bad.plan"), MissionFileError);
  std::string no_params = kPlan;
  no_params.replace(no_params.find("[0, 0, 0, 90, 47.398742, 8.545594, 10]"),
                    std::string("[0, 0, 0, 90, 47.398742, 8.545594, 10]").size(), "[0, 0]");
  try {
    parse_qgc_plan(no_params, "bad.plan");
    FAIL() << "expected a MissionFileError";
  } catch (const MissionFileError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.plan: mission.items[1].params"), std::string::npos)
        << e.what();
  }
  std::string bad_latitude = kPlan;
  bad_latitude.replace(bad_latitude.find("47.398742"), 9, "147.39874");
  EXPECT_THROW(parse_qgc_plan(bad_latitude, "bad.plan"), MissionFileError);
}

std::string error_of_plan(const std::string& text) {
  try {
    (void)parse_qgc_plan(text, "bad.plan");
  } catch (const MissionFileError& e) {
    return e.what();
  }
  return "";
}

// Found by fuzz_mission: a doJumpId of 3.3e78 reached a conversion to int past its range.
TEST(QgcPlan, AnIntegerFieldPastIntsRangeIsAnErrorNamingTheItem) {
  for (const char* value : {"3.3e78", "4294967296", "-9000000000", "1.5"}) {
    std::string plan = kPlan;
    plan.replace(plan.find("\"doJumpId\": 2"), 13, std::string("\"doJumpId\": ") + value);
    const std::string e = error_of_plan(plan);
    EXPECT_NE(e.find("bad.plan: mission.items[1].doJumpId: expected an integer"), std::string::npos)
        << value << ": " << e;
  }
}

// A value nested thousands of levels deep was dumped whole into the error (SIGSEGV at 100,000
// levels): nesting past 64 levels is refused where it starts, and a list is named, not dumped.
TEST(QgcPlan, DeepNestingIsRefusedAndAListIsNeverDumpedIntoTheError) {
  std::string deep = kPlan;
  const std::string nested = std::string(100000, '[') + std::string(100000, ']');
  deep.replace(deep.find("[0, 0, 0, 90,") + 1, 1, nested);
  EXPECT_NE(error_of_plan(deep).find("bad.plan:14: mission.items[1].params[0][0][0][0]...: nested "
                                     "more than 64 levels deep"),
            std::string::npos)
      << error_of_plan(deep).substr(0, 300);
  std::string list = kPlan;
  list.replace(list.find("[0, 0, 0, 90,") + 1, 1, "[1, 2, 3]");
  EXPECT_EQ(error_of_plan(list),
            "bad.plan: mission.items[1].params[0]: expected a number, got a list of 3 values");
}

// A heading of 1e308 rad is a direction: written as a finite yaw (it overflowed to NaN). A waypoint
// whose numbers are not finite is refused by both writers, with its index.
TEST(MissionWriters, WriteNoNaNAndRefuseAWaypointThatIsNotFinite) {
  const GeodeticPoint home{kHomeLat, kHomeLon, kHomeAlt};
  Waypoint w;
  w.position_g = Vector3(10.0, 20.0, 5.0);
  w.heading = 1e308;
  const std::string wpl = write_qgc_wpl(home, {w});
  const std::string plan = write_qgc_plan(home, {w});
  for (const std::string& text : {wpl, plan}) {
    EXPECT_EQ(text.find("nan"), std::string::npos) << text;
    EXPECT_EQ(text.find("inf"), std::string::npos) << text;
  }
  const GroundStationMission back =
      parse_qgc_wpl(wpl, "rt.waypoints", 5e4, 1000, MissionReading::Flight);
  ASSERT_EQ(back.sequence.size(), 1u);
  EXPECT_NEAR(
      std::remainder(back.sequence[0].heading - std::remainder(1e308, 2.0 * kPi), 2.0 * kPi), 0.0,
      1e-9);
  w.position_g.y() = std::numeric_limits<double>::quiet_NaN();
  for (const bool as_plan : {true, false}) {
    try {
      (void)(as_plan ? write_qgc_plan(home, {w}) : write_qgc_wpl(home, {w}));
      ADD_FAILURE() << "a NaN waypoint was written";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("waypoint 1: its y is not finite"), std::string::npos)
          << e.what();
    }
  }
}

// A QGC WPL 110 mission (tab-separated): home, a takeoff, two waypoints, a land.
const char* kWpl =
    "QGC WPL 110\n"
    "0\t1\t0\t16\t0\t0\t0\t0\t47.397742\t8.545594\t488.0\t1\n"
    "1\t0\t3\t22\t0\t0\t0\t0\t47.397742\t8.545594\t5.0\t1\n"
    "2\t0\t3\t16\t0\t0\t0\t180\t47.397742\t8.546594\t5.0\t1\n"
    "3\t0\t3\t16\t0\t0\t0\t0\t47.396742\t8.546594\t8.0\t1\n"
    "4\t0\t3\t21\t0\t0\t0\t0\t47.396742\t8.546594\t0.0\t1\n";

// fuzz_mission: nlohmann_json's own exceptions (a number past double's range, a key of the wrong
// type) escaped parse_qgc_plan instead of a MissionFileError naming the file.
TEST(QgcPlan, JsonLibraryErrorsAreMissionFileErrors) {
  for (const std::string text :
       {std::string("{\"fileType\": 1111111111111111111111e11111}"),
        std::string("{\"fileType\": 5, \"mission\": {}}"),
        std::string("{\"fileType\": \"Plan\", \"mission\": {\"plannedHomePosition\": "
                    "[0, 0, 0], \"items\": [{\"type\": 3}]}}")}) {
    try {
      parse_qgc_plan(text, "f.plan");
      ADD_FAILURE() << "no error for " << text;
    } catch (const MissionFileError& e) {
      EXPECT_NE(std::string(e.what()).find("f.plan"), std::string::npos) << e.what();
    }
  }
}

TEST(QgcWpl, LoadsWaypointsToLocalEastNorthUp) {
  const GroundStationMission m = parse_qgc_wpl(kWpl, "test.waypoints");
  ASSERT_EQ(m.places.size(), 2u);
  EXPECT_NEAR(m.places[0].pose.position_g.x(), 0.001 * metres_per_degree_east(), 0.01);
  EXPECT_NEAR(m.places[0].pose.position_g.y(), 0.0, 0.01);
  EXPECT_NEAR(m.places[0].pose.position_g.z(), 5.0, 0.01);
  EXPECT_NEAR(m.places[0].pose.heading, -kPi / 2.0, 1e-12);  // yaw 180° (south)
  EXPECT_NEAR(m.places[1].pose.position_g.x(), 0.001 * metres_per_degree_east(), 0.01);
  EXPECT_NEAR(m.places[1].pose.position_g.y(), -0.001 * metres_per_degree_north(), 0.01);
  EXPECT_NEAR(m.places[1].pose.position_g.z(), 8.0, 0.01);
  EXPECT_NEAR(m.places[1].pose.heading, kPi / 2.0, 1e-12);  // yaw 0° (north)
  EXPECT_EQ(m.warnings.size(), 2u);                         // takeoff and land
}

TEST(QgcWpl, MalformedLinesNameTheLine) {
  std::string short_line = kWpl;
  short_line.replace(short_line.find("3\t0\t3\t16"), 8, "3\t0\t3");
  try {
    parse_qgc_wpl(short_line, "m.waypoints");
    FAIL() << "expected a MissionFileError";
  } catch (const MissionFileError& e) {
    EXPECT_NE(std::string(e.what()).find("m.waypoints:5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_qgc_wpl("QGC WPL 100\n", "m.waypoints"), MissionFileError);
  std::string not_a_number = kWpl;
  not_a_number.replace(not_a_number.find("8.546594\t5.0"), 8, "8.5x6594");
  EXPECT_THROW(parse_qgc_wpl(not_a_number, "m.waypoints"), MissionFileError);
  // fuzz_mission: a command code past int's range was cast to int (undefined behaviour).
  std::string huge_command = kWpl;
  huge_command.replace(huge_command.find("2\t0\t3\t16"), 8, "2\t0\t3\t11111111111182");
  try {
    parse_qgc_wpl(huge_command, "m.waypoints");
    FAIL() << "expected a MissionFileError";
  } catch (const MissionFileError& e) {
    EXPECT_NE(std::string(e.what()).find("m.waypoints:4"), std::string::npos) << e.what();
  }
  std::string local_frame = kWpl;
  local_frame.replace(local_frame.find("2\t0\t3\t16"), 8, "2\t0\t1\t16");
  EXPECT_THROW(parse_qgc_wpl(local_frame, "m.waypoints"), MissionFileError);
}

TEST(MissionFile, TellsTheFormatsApartByContent) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("wayguide_ground_station_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "a.plan") << kPlan;
  std::ofstream(dir / "b.txt") << kWpl;
  std::ofstream(dir / "c.txt") << "hello\n";
  EXPECT_EQ(read_mission_file((dir / "a.plan").string()).places.size(), 2u);
  EXPECT_EQ(read_mission_file((dir / "b.txt").string()).places.size(), 2u);
  EXPECT_THROW(read_mission_file((dir / "c.txt").string()), MissionFileError);
  EXPECT_THROW(read_mission_file((dir / "missing.plan").string()), MissionFileError);
}

TEST(GeodeticToEnu, HomeIsTheOriginAndUpIsUp) {
  const GeodeticPoint home{kHomeLat, kHomeLon, kHomeAlt};
  EXPECT_NEAR(geodetic_to_enu(home, home).norm(), 0.0, 1e-9);
  const Vector3 up = geodetic_to_enu(home, {kHomeLat, kHomeLon, kHomeAlt + 100.0});
  EXPECT_NEAR(up.z(), 100.0, 1e-6);
  EXPECT_NEAR(up.head<2>().norm(), 0.0, 1e-6);
}

}  // namespace
}  // namespace wayguide::scenario

namespace wayguide::scenario {
namespace {

// A planned sequence written as .plan and WPL reads back as the same waypoints, to 1e-6 m, in
// both hemispheres and across the antimeridian.
TEST(MissionWriter, PlanAndWplRoundTripToAMicrometre) {
  std::vector<Waypoint> sequence;
  for (int k = 0; k < 40; ++k) {
    Waypoint w;
    w.position_g = Vector3(250.0 * std::cos(0.3 * k) + 3.7 * k, 180.0 * std::sin(0.2 * k) - 1000.0,
                           5.0 + 0.75 * k);
    w.heading = std::remainder(0.4 * k, 2.0 * kPi);
    w.hold_time = k % 5 == 0 ? 2.5 : 0.0;
    if (k >= 20) w.speed = 3.0;
    sequence.push_back(w);
  }
  for (const GeodeticPoint home :
       {GeodeticPoint{kHomeLat, kHomeLon, kHomeAlt}, GeodeticPoint{-33.8688, 151.2093, 40.0},
        GeodeticPoint{64.1, 179.999, 10.0}}) {
    for (const bool plan : {true, false}) {
      const GroundStationMission m =
          plan ? parse_qgc_plan(write_qgc_plan(home, sequence), "rt.plan", 5e4, 1000,
                                MissionReading::Flight)
               : parse_qgc_wpl(write_qgc_wpl(home, sequence), "rt.waypoints", 5e4, 1000,
                               MissionReading::Flight);
      ASSERT_EQ(m.sequence.size(), sequence.size()) << (plan ? "plan" : "wpl");
      EXPECT_TRUE(m.sequence_warnings.empty()) << m.sequence_warnings.front();
      for (std::size_t i = 0; i < sequence.size(); ++i) {
        EXPECT_LE((m.sequence[i].position_g - sequence[i].position_g).norm(), 1e-6)
            << (plan ? "plan" : "wpl") << " waypoint " << i << " home " << home.longitude_deg;
        EXPECT_NEAR(std::remainder(m.sequence[i].heading - sequence[i].heading, 2.0 * kPi), 0.0,
                    1e-9);
        EXPECT_EQ(m.sequence[i].hold_time, sequence[i].hold_time);
      }
      EXPECT_EQ(m.sequence[25].speed, 3.0);
    }
  }
}

}  // namespace
}  // namespace wayguide::scenario
