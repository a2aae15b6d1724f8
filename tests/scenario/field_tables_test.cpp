// The key tables of docs/scenarios.md are the parameter structs' field lists: each block between
// `<!-- fields: NAME -->` and `<!-- end fields -->` must be what scenario_field_tables() makes
// of it. WAYGUIDE_UPDATE_DOCS=1 rewrites the blocks instead (then review the diff).
#include "wayguide/scenario/field_tables.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "docs_block.hpp"
#include "wayguide/config/field_reader.hpp"
#include "wayguide/config/yaml_util.hpp"
#include "wayguide/vehicle/params.hpp"

namespace wayguide {
namespace {

const std::string kDoc = std::string(WAYGUIDE_SOURCE_DIR) + "/docs/scenarios.md";

TEST(FieldTables, DocsTablesAreTheFieldLists) {
  testing::expect_field_tables(kDoc, scenario::scenario_field_tables());
}

TEST(FieldTables, DefaultsComeFromTheStruct) {
  const auto rows = config::field_rows<VehicleParams>("vehicle.");
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0].key, "vehicle.mass");
  EXPECT_EQ(rows[0].default_value, "1");
  EXPECT_EQ(rows[0].rule, "> 0");
  // half_frontal_angle = π/4 is shown as such.
  bool found = false;
  for (const auto& r : rows)
    if (r.key == "vehicle.half_frontal_angle") {
      EXPECT_EQ(r.default_value, "pi/4");
      found = true;
    }
  EXPECT_TRUE(found);
  // Nested structs are listed under their key.
  bool rotor = false;
  for (const auto& r : rows) rotor = rotor || r.key == "vehicle.rotor.max_speed";
  EXPECT_TRUE(rotor);
}

TEST(FieldTables, ReaderAppliesTheRulesWithFileLineAndKey) {
  const YAML::Node node = config::parse_yaml_text("mass: 2\nrotor: {max_speed: -1}\n", "v.yaml");
  config::YamlMap map(node, "v.yaml", "vehicle");
  VehicleParams v;
  try {
    config::read_fields(map, v);
    FAIL() << "a negative max_speed was accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_STREQ(e.what(), "v.yaml:2: vehicle.rotor.max_speed: must be > 0, got -1");
  }
  EXPECT_EQ(v.mass, 2.0);  // read before the bad key
}

TEST(FieldTables, ValidatorNamesTheFieldAndTheValue) {
  VehicleParams v;
  v.inertia_diagonal.y() = 0.0;
  try {
    v.validate();
    FAIL() << "a zero inertia was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "vehicle.inertia[1] must be > 0, got 0");
  }
  VehicleParams w;
  w.rotor.time_constant = -0.5;
  try {
    w.validate();
    FAIL() << "a negative time constant was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "vehicle.rotor.time_constant must be > 0, got -0.5");
  }
}

}  // namespace
}  // namespace wayguide
