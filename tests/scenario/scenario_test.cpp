#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../config_error.hpp"
#include "wayguide/config/subprocess.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide::scenario {

using config::ConfigError;

using config::run_program;
using config::SpawnOptions;
namespace {

std::string paper_text() {
  std::ifstream in(std::string(WAYGUIDE_SOURCE_DIR) + "/experiments/paper/scenario.yaml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Replaces the first occurrence of `from` in the paper scenario's text.
std::string edited(const std::string& from, const std::string& to) {
  std::string text = paper_text();
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

// Parses and expects a ConfigError whose message matches `pattern`.
void expect_error(const std::string& text, const std::string& pattern) {
  testing::expect_config_error([&] { (void)parse_scenario(text, "bad.yaml"); }, text, pattern);
}

TEST(Scenario, PaperFileEqualsTheBuiltInDefault) {
  const Scenario file =
      load_scenario(std::string(WAYGUIDE_SOURCE_DIR) + "/experiments/paper/scenario.yaml");
  const Scenario built = paper_scenario();
  EXPECT_EQ(file.sim.waypoints.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(file.sim.waypoints[i].position_g, built.sim.waypoints[i].position_g);
    EXPECT_EQ(file.sim.waypoints[i].heading, built.sim.waypoints[i].heading);
  }
  EXPECT_DOUBLE_EQ(built.sim.waypoints[0].heading, 3.14159265358979323846 / 6.0);
  EXPECT_EQ(built.guidance_names, (std::vector<std::string>{"agsmc", "unsupervised"}));
  EXPECT_EQ(built.guidance_model.stiffness, Eigen::Vector4d(3, 3, 3, 3));
  EXPECT_EQ(built.guidance_model.damping, Eigen::Vector4d(4.5, 4.5, 4.5, 4.5));
  EXPECT_EQ(built.sim.end.duration, 40.0);
}

TEST(Scenario, RejectsAnUnknownKeyWithFileLineAndKey) {
  expect_error(edited("  duration: 40.0", "  duration: 40.0\n  durration: 3"),
               R"(^bad\.yaml:\d+: simulation\.durration: unknown key)");
}

TEST(Scenario, RejectsAWrongType) {
  expect_error(edited("mass: 1.0", "mass: heavy"),
               R"(bad\.yaml:\d+: vehicle\.mass: expected a number, got 'heavy')");
}

TEST(Scenario, RejectsNaN) {
  expect_error(edited("mass: 1.0", "mass: .nan"), R"(bad\.yaml:\d+: vehicle\.mass)");
}

TEST(Scenario, RejectsANonPositiveMass) {
  expect_error(edited("mass: 1.0", "mass: -1"),
               R"(bad\.yaml:18: vehicle\.mass: must be > 0, got -1)");
}

TEST(Scenario, RejectsANonPositiveGain) {
  expect_error(edited("K3: [3, 3, 3]", "K3: [3, 0, 3]"),
               R"(inner_loop\.K3: entry 1 must be > 0, got 0)");
}

TEST(Scenario, ReadsTheThrustModeAndRejectsAnUnknownOne) {
  EXPECT_EQ(parse_scenario(edited("thrust: norm", "thrust: projection"), "ok.yaml")
                .sim.inner_loop.thrust_mode,
            ThrustMode::Projection);
  expect_error(
      edited("thrust: norm", "thrust: both"),
      R"(^bad\.yaml:\d+: inner_loop\.thrust: must be one of norm, projection, got 'both')");
}

TEST(Scenario, RejectsAnEmptyWaypointList) {
  std::string text = paper_text();
  const auto start = text.find("  list:");
  const auto end = text.find("disturbances:");
  text.replace(start, end - start, "  list: []\n\n");
  expect_error(text, R"(waypoints\.list: the waypoint list is empty)");
}

TEST(Scenario, RejectsAMalformedWaypoint) {
  expect_error(edited("- [0, 1, 1, pi/6]", "- [0, 1, 1]"),
               R"(waypoints\.list\[1\]: a waypoint is a list \[x, y, z, psi\])");
}

TEST(Scenario, RejectsAnUnknownDisturbanceType) {
  expect_error(edited("type: sinusoid", "type: gust"),
               R"(disturbances\[0\]\.type: must be one of)");
}

TEST(Scenario, RejectsBadYamlSyntaxWithTheLine) {
  expect_error("name: x\nvehicle: [1, 2\n", R"(^bad\.yaml:\d+: YAML syntax error)");
}

TEST(Scenario, ReadsPiExpressions) {
  const Scenario sc =
      parse_scenario(edited("initial_heading: 0.0", "initial_heading: -2*pi/3"), "x.yaml");
  EXPECT_DOUBLE_EQ(sc.sim.initial_heading, -2.0 * 3.14159265358979323846 / 3.0);
}

TEST(Scenario, ReadsObstacles) {
  const Scenario sc =
      parse_scenario(paper_text() +
                         "environment:\n  vehicle_radius: 0.2\n  obstacles:\n"
                         "    - {type: sphere, center: [5, 5, 1], radius: 0.5}\n"
                         "    - {type: cylinder, center: [2, 0], radius: 0.3, z_min: 0, z_max: 3}\n"
                         "    - {type: box, min: [0, 3, 0], max: [1, 4, 2]}\n",
                     "x.yaml");
  ASSERT_EQ(sc.sim.environment.obstacles.size(), 3u);
  EXPECT_NEAR(sc.sim.environment.distance(Vector3(5, 5, 2)), 0.5, 1e-12);
  EXPECT_NEAR(sc.sim.environment.distance(Vector3(2.5, 0, 1)), 0.2, 1e-12);
  EXPECT_NEAR(sc.sim.environment.distance(Vector3(0.5, 3.5, 3)), 1.0, 1e-12);
  EXPECT_NEAR(sc.sim.environment.distance(Vector3(0.5, 3.5, 1)), -0.5, 1e-12);  // inside the box
}

// The command itself: a bad scenario is an error on stderr and a non-zero exit, and nothing runs.
TEST(WayguideCommand, ExitsNonZeroOnABadScenario) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("wayguide_bad_scenario_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  { std::ofstream(dir / "bad.yaml") << edited("mass: 1.0", "mass: 0"); }
  SpawnOptions to_file;
  to_file.stderr_file = dir / "err.txt";
  const int rc = run_program({WAYGUIDE_BINARY, "run", (dir / "bad.yaml").string(), "--no-plots",
                              "--out", (dir / "out").string()},
                             to_file);
  EXPECT_NE(rc, 0);
  std::ifstream err(dir / "err.txt");
  std::stringstream s;
  s << err.rdbuf();
  EXPECT_NE(s.str().find("vehicle.mass: must be > 0, got 0"), std::string::npos) << s.str();
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

}  // namespace
}  // namespace wayguide::scenario
