// The `planning` section of a scenario: read through the field list of PlanOptions, with the
// defaults of the structs, errors that name the file, the line and the key, and the hand-written
// keys and rules (home, max_roadmap_samples' default and its tie to roadmap_samples).
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "../config_error.hpp"
#include "wayguide/config/yaml_util.hpp"
#include "wayguide/planners/scenario_planning.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide::planners {
namespace {

const std::string kHead =
    "simulation: {end: after_last_waypoint}\n"
    "environment:\n  bounds: {min: [-1, -1, 0], max: [5, 5, 3]}\n"
    "places: {list: [[3, 3, 1, 0]]}\n"
    "planning:\n";

PlanOptions read(const std::string& planning) {
  const scenario::Scenario s = scenario::parse_scenario(kHead + planning, "p.yaml");
  PlanOptions options;
  problem_from_scenario(s, options);
  return options;
}

void expect_error(const std::string& planning, const std::string& pattern) {
  testing::expect_config_error([&] { (void)read(planning); }, planning, pattern);
}

TEST(PlanningKeys, AbsentKeysKeepTheDefaults) {
  const PlanOptions read_options = read("  {}\n");
  const PlanOptions defaults;
  EXPECT_EQ(read_options.connector.planner, defaults.connector.planner);
  EXPECT_EQ(read_options.seed, defaults.seed);
  EXPECT_EQ(read_options.connector.roadmap_samples, defaults.connector.roadmap_samples);
  EXPECT_EQ(read_options.connector.max_roadmap_samples, defaults.connector.max_roadmap_samples);
  EXPECT_EQ(read_options.ordering.exact_limit, defaults.ordering.exact_limit);
  EXPECT_EQ(read_options.intermediate_heading, defaults.intermediate_heading);
  EXPECT_EQ(read_options.max_step_length, defaults.max_step_length);
}

TEST(PlanningKeys, EveryKeyIsRead) {
  const PlanOptions o = read(
      "  planner: bit_star\n  seed: 7\n  path_margin: 0.2\n  resolution: 0.002\n"
      "  roadmap_samples: 100\n  max_roadmap_samples: 200\n  iterations_per_pair: 30\n"
      "  time_budget: 5\n  simplify: false\n  exact_limit: 4\n"
      "  intermediate_heading: travel_direction\n  max_step_length: 0\n  max_heading_step: 0.25\n");
  EXPECT_EQ(o.connector.planner, PlannerKind::BitStar);
  EXPECT_EQ(o.seed, 7u);
  EXPECT_EQ(o.connector.path_margin, 0.2);
  EXPECT_EQ(o.connector.resolution, 0.002);
  EXPECT_EQ(o.connector.roadmap_samples, 100u);
  EXPECT_EQ(o.connector.max_roadmap_samples, 200u);
  EXPECT_EQ(o.connector.iterations_per_pair, 30u);
  EXPECT_EQ(o.connector.time_budget, 5.0);
  EXPECT_FALSE(o.connector.simplify);
  EXPECT_EQ(o.ordering.exact_limit, 4u);
  EXPECT_EQ(o.intermediate_heading, IntermediateHeading::TravelDirection);
  EXPECT_EQ(o.max_step_length, 0.0);
  EXPECT_EQ(o.max_heading_step, 0.25);
}

// The one list of planner names: the key, to_string() and planner_kind_from_string() agree;
// likewise the intermediate headings' names and to_string().
TEST(PlanningKeys, PlannerNamesRoundTripThroughTheOneList) {
  for (const auto& [name, kind] : planner_kinds()) {
    EXPECT_STREQ(to_string(kind), name);
    EXPECT_EQ(planner_kind_from_string(name), kind);
    EXPECT_EQ(read(std::string("  planner: ") + name + "\n").connector.planner, kind);
  }
  ASSERT_EQ(intermediate_headings().size(), 2u);
  for (const auto& [name, heading] : intermediate_headings()) {
    EXPECT_STREQ(to_string(heading), name);
    EXPECT_EQ(read(std::string("  intermediate_heading: ") + name + "\n").intermediate_heading,
              heading);
  }
  EXPECT_STREQ(to_string(IntermediateHeading::TravelDirection), "travel_direction");
  try {
    planner_kind_from_string("prm");
    ADD_FAILURE() << "accepted 'prm'";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "planning.planner must be one of prm_star, rrt_star, informed_rrt_star, "
                 "bit_star; got 'prm'");
  }
}

TEST(PlanningKeys, TheRoadmapCeilingDefaultsToAtLeastItsStart) {
  EXPECT_EQ(read("  roadmap_samples: 30000\n").connector.max_roadmap_samples, 30000u);
  EXPECT_EQ(read("  roadmap_samples: 100\n").connector.max_roadmap_samples, 24000u);
  expect_error("  roadmap_samples: 300\n  max_roadmap_samples: 200\n",
               R"(^p\.yaml:6: planning: planning\.max_roadmap_samples must be >= )"
               R"(roadmap_samples, got 200$)");
}

TEST(PlanningKeys, BadValuesNameTheFileTheLineAndTheKey) {
  expect_error("  seed: 1\n  resolution: 0\n", R"(^p\.yaml:7: planning\.resolution: must be > 0)");
  expect_error("  path_margin: -1\n", R"(^p\.yaml:6: planning\.path_margin: must be >= 0)");
  expect_error("  planner: prm\n",
               R"(^p\.yaml:6: planning\.planner: must be one of prm_star, rrt_star, )"
               R"(informed_rrt_star, bit_star)");
  expect_error("  seed: -3\n", R"(^p\.yaml:6: planning\.seed: expected a non-negative integer)");
  // OMPL's generator takes 32 bits: a larger seed is refused, not wrapped onto a smaller one.
  EXPECT_EQ(read("  seed: 4294967295\n").seed, 4294967295u);
  expect_error("  seed: 4294967297\n",
               R"(^p\.yaml:6: planning\.seed: must be below 2\^32 = 4294967296, got 4294967297$)");
  // Read without a rule before, these were found by validate() at the section's line.
  expect_error("  roadmap_samples: 0\n", R"(^p\.yaml:6: planning\.roadmap_samples: must be >= 1$)");
  expect_error("  seed: 2\n  iterations_per_pair: 0\n",
               R"(^p\.yaml:7: planning\.iterations_per_pair: must be >= 1$)");
  // The ceiling of exact_limit and the hand-written home keep their messages.
  expect_error("  exact_limit: 17\n",
               R"(^p\.yaml:6: planning: planning\.exact_limit must be <= 16 \(Held-Karp needs )");
  expect_error("  home: [91, 0, 0]\n", R"(^p\.yaml:6: planning\.home: expected \[latitude)");
  // home is not listed while absent: it is looked up with has() before it is read.
  expect_error("  plannr: rrt_star\n",
               R"(^p\.yaml:6: planning\.plannr: unknown key \(known here: planner, seed, )"
               R"(path_margin, resolution, roadmap_samples, max_roadmap_samples, )"
               R"(iterations_per_pair, time_budget, simplify, exact_limit, intermediate_heading, )"
               R"(max_step_length, max_heading_step\)$)");
}

}  // namespace
}  // namespace wayguide::planners
