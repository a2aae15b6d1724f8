// Inputs the fuzzers (tests/fuzz/) found that broke a reader's contract, kept so they stay fixed.
// Each reader must return or throw its documented error naming the file; the original inputs are
// also in tests/fuzz/corpus/<reader>/regression-*, which every fuzzing run replays first.
#include <gtest/gtest.h>

#include <string>

#include <yaml-cpp/yaml.h>

#include "wayguide/app/campaign.hpp"
#include "wayguide/config/yaml_util.hpp"
#include "wayguide/scenario/guidance_registry.hpp"
#include "wayguide/scenario/scenario.hpp"
#ifdef WAYGUIDE_HAS_ESTIMATORS
#include <stdexcept>

#include "wayguide/estimators/log_readers.hpp"
#endif

namespace wayguide::scenario {

using config::ConfigError;

using app::parse_campaign;
namespace {

// Placed beside the paper's scenario, as fuzz_campaign places its inputs.
const std::string kCampaignFile = std::string(WAYGUIDE_SOURCE_DIR) + "/experiments/paper/fuzz.yaml";

void expect_config_error_naming_the_file(const std::string& yaml, const std::string& key) {
  const GuidanceRegistry registry = GuidanceRegistry::with_core_laws();
  try {
    (void)parse_campaign(YAML::Load(yaml), kCampaignFile, true, registry);
    FAIL() << "no error for:\n" << yaml;
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("fuzz.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find(key), std::string::npos) << what;
  }
  // Anything else (yaml-cpp's BadConversion before the fix) escapes and fails the test.
}

// fuzz_campaign: a complex YAML key (`? ...`) in a setting's `set:` map threw yaml-cpp's
// "bad conversion" without the file's name.
TEST(CampaignFuzzRegression, ComplexKeyInSetIsAConfigError) {
  expect_config_error_naming_the_file(
      "name: c\nscenarios: [scenario.yaml]\nmethods: [agsmc]\nseeds: [1]\n"
      "settings:\n  - name: s\n    set:\n      ? path: guidance.agsmc.epsilon.0\n      : 1\n",
      "set");
}

// Same defect, found by reading the code the finding pointed at: a sweep's `paths` holding a map.
TEST(CampaignFuzzRegression, NonTextSweepPathIsAConfigError) {
  expect_config_error_naming_the_file(
      "name: c\nscenarios: [scenario.yaml]\nmethods: [agsmc]\nseeds: [1]\n"
      "settings:\n  - name: s\n    sweep:\n      name: e\n      paths: [{a: b}]\n"
      "      values: [1, 2]\n",
      "paths");
}

// fuzz_campaign: a complex key directly inside a setting's mapping reached YamlMap::finish(),
// which converted every key to text with yaml-cpp's as<std::string>() and threw BadConversion.
TEST(CampaignFuzzRegression, ComplexKeyInASettingIsAConfigError) {
  expect_config_error_naming_the_file(
      "name: c\nscenarios: [scenario.yaml]\nmethods: [agsmc]\nseeds: [1]\n"
      "settings:\n  - name: s\n    ? path: guidance.agsmc.epsilon.0\n    : 1\n",
      "keys must be plain text");
}

// The same conversion in the scenario reader's guidance section.
TEST(ScenarioFuzzRegression, ComplexKeyInTheGuidanceSectionIsAConfigError) {
  try {
    (void)parse_scenario("waypoints: {list: [[0, 0, 1, 0]]}\nguidance:\n  ? {a: b}\n  : {}\n",
                         "fuzz.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("fuzz.yaml:3"), std::string::npos) << e.what();
  }
}

#ifdef WAYGUIDE_HAS_ESTIMATORS
// fuzz_column_mapping: a list item that is a map (`position: [x, y, :]`) threw yaml-cpp's
// "bad conversion" instead of the documented std::invalid_argument naming the file.
TEST(ColumnMappingFuzzRegression, MapInsideAColumnListIsAnInvalidArgumentNamingTheFile) {
  try {
    (void)estimators::parse_column_mapping("time: t\nposition: [x, y, :]\n", "fuzz/mapping.yaml");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fuzz/mapping.yaml:2"), std::string::npos) << e.what();
  }
}
#endif

}  // namespace
}  // namespace wayguide::scenario
