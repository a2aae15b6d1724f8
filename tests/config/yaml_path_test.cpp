// Dotted paths into a YAML tree, as `run --set`, the Python module and campaign settings use them.
#include "wayguide/config/yaml_path.hpp"

#include <gtest/gtest.h>

#include <string>

#include "wayguide/config/yaml_util.hpp"

namespace wayguide::config {
namespace {

YAML::Node tree() {
  return YAML::Load(
      "guidance: {agsmc: {c1: [1, 2, 3]}}\n"
      "waypoints: {list: [[0, 0, 1, 0], [1, 0, 1, 0]]}\n"
      "name: paper\n");
}

// The message of the ConfigError `f` throws, or "" when it throws none.
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlPath, SetsMapKeysAndListEntriesAndCreatesMissingMaps) {
  YAML::Node t = tree();
  set_yaml_path(t, "guidance.agsmc.c1.1", YAML::Node(7), "cli");
  set_yaml_path(t, "waypoints.list.1.0", YAML::Node(2.5), "cli");
  set_yaml_path(t, "simulation.initial_velocity", YAML::Load("[0.5, -0.5, 0.3]"), "cli");
  EXPECT_EQ(t["guidance"]["agsmc"]["c1"][1].as<int>(), 7);
  EXPECT_EQ(t["guidance"]["agsmc"]["c1"][0].as<int>(), 1);
  EXPECT_DOUBLE_EQ(t["waypoints"]["list"][1][0].as<double>(), 2.5);
  ASSERT_TRUE(t["simulation"].IsMap());
  EXPECT_DOUBLE_EQ(t["simulation"]["initial_velocity"][2].as<double>(), 0.3);
}

TEST(YamlPath, TheValueIsCopiedNotShared) {
  YAML::Node t = tree();
  YAML::Node value = YAML::Load("[1, 2]");
  set_yaml_path(t, "a.b", value, "cli");
  value[0] = 9;
  EXPECT_EQ(t["a"]["b"][0].as<int>(), 1);
}

TEST(YamlPath, AnImpossibleStepIsAnErrorNamingWhereAndThePath) {
  YAML::Node t = tree();
  EXPECT_EQ(error_of([&] { set_yaml_path(t, "guidance..c1", YAML::Node(1), "file.yaml:3"); }),
            "file.yaml:3: 'guidance..c1' is not a dotted path");
  EXPECT_EQ(error_of([&] { set_yaml_path(t, "", YAML::Node(1), "cli"); }),
            "cli: '' is not a dotted path");
  EXPECT_EQ(error_of([&] { set_yaml_path(t, "waypoints.list.2", YAML::Node(1), "cli"); }),
            "cli: override 'waypoints.list.2': '2' is not an index of a list of 2");
  // An index too large for any list is no index, not an exception from the conversion.
  EXPECT_EQ(error_of([&] {
              set_yaml_path(t, "waypoints.list.99999999999999999999", YAML::Node(1), "cli");
            }),
            "cli: override 'waypoints.list.99999999999999999999': '99999999999999999999' is not "
            "an index of a list of 2");
  EXPECT_EQ(error_of([&] { set_yaml_path(t, "name.first", YAML::Node(1), "cli"); }),
            "cli: override 'name.first': 'name' is a value, not a mapping");
}

TEST(YamlPath, ScalesEveryNumberUnderAPath) {
  YAML::Node t = tree();
  scale_yaml_path(t, "guidance.agsmc.c1", 2.0, "setting");
  EXPECT_DOUBLE_EQ(t["guidance"]["agsmc"]["c1"][0].as<double>(), 2.0);
  EXPECT_DOUBLE_EQ(t["guidance"]["agsmc"]["c1"][2].as<double>(), 6.0);
  scale_yaml_path(t, "waypoints.list.1", 0.5, "setting");
  EXPECT_DOUBLE_EQ(t["waypoints"]["list"][1][0].as<double>(), 0.5);
  EXPECT_DOUBLE_EQ(t["waypoints"]["list"][0][2].as<double>(), 1.0);  // another entry: unscaled
}

TEST(YamlPath, ScalingAMissingPathOrAWordIsAnError) {
  YAML::Node t = tree();
  EXPECT_EQ(error_of([&] { scale_yaml_path(t, "guidance.smc", 2.0, "setting"); }),
            "setting: path 'guidance.smc' does not exist in the scenario");
  EXPECT_NE(error_of([&] { scale_yaml_path(t, "name", 2.0, "setting"); }), "");
}

}  // namespace
}  // namespace wayguide::config
