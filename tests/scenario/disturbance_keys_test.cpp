// The disturbance terms' keys, read through the field lists of SinusoidAxes, SineComponent,
// DrydenParams and DragParams: the defaults of the structs (the paper's for a sinusoid), errors
// that name the file, the line and the key, and validate()'s messages.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "../config_error.hpp"
#include "wayguide/config/yaml_util.hpp"
#include "wayguide/scenario/scenario.hpp"
#include "wayguide/sim/disturbances.hpp"
#include "wayguide/sim/wind.hpp"

namespace wayguide::scenario {
namespace {

std::unique_ptr<Disturbance> build(const std::string& yaml) {
  const YAML::Node node = YAML::Load(yaml);
  config::YamlMap map(node, "d.yaml", "disturbances[0]");
  return build_disturbance_term(map);
}

void expect_error(const std::string& yaml, const std::string& pattern) {
  testing::expect_config_error([&] { (void)build(yaml); }, yaml, pattern);
}

TEST(SinusoidKeys, AbsentKeysKeepThePapersValues) {
  const auto d = build("type: sinusoid\nforce: {amplitude: 0.5}\ntorque: {phase: [0, 1, 2]}\n");
  const auto* s = dynamic_cast<const SinusoidalDisturbance*>(d.get());
  ASSERT_NE(s, nullptr);
  const SinusoidalDisturbance paper = SinusoidalDisturbance::paper();
  EXPECT_EQ(s->force().amplitude, Vector3::Constant(0.5));
  EXPECT_EQ(s->force().angular_frequency, paper.force().angular_frequency);
  EXPECT_EQ(s->force().phase, paper.force().phase);
  EXPECT_EQ(s->torque().amplitude, paper.torque().amplitude);
  EXPECT_EQ(s->torque().angular_frequency, paper.torque().angular_frequency);
  EXPECT_EQ(s->torque().phase, Vector3(0, 1, 2));
}

TEST(SinusoidKeys, BadKeysNameTheFileTheLineAndTheKey) {
  expect_error("type: sinusoid\nforce:\n  phase: [1, 2]\n",
               R"(^d\.yaml:3: disturbances\[0\]\.force\.phase: )");
  expect_error("type: sinusoid\ntorque: {amplitud: 1}\n",
               R"(^d\.yaml:2: disturbances\[0\]\.torque\.amplitud: unknown key \(known here: )"
               R"(amplitude, angular_frequency, phase\)$)");
}

TEST(SumOfSinesKeys, ItemsAreReadThroughTheFieldList) {
  const auto d = build(
      "type: sum_of_sines\nforce:\n  - {amplitude: [1, 0, 0], angular_frequency: 2, phase: "
      "[0.5, 0, 0]}\n");
  ASSERT_NE(d, nullptr);
  const Wrench w = d->wrench(0.3, PlantState{});
  EXPECT_DOUBLE_EQ(w.force_g.x(), std::sin(2.0 * 0.3 + 0.5));
  EXPECT_DOUBLE_EQ(w.force_g.y(), 0.0);
  expect_error("type: sum_of_sines\ntorque:\n  - {angular_frequency: fast}\n",
               R"(^d\.yaml:3: disturbances\[0\]\.torque\[0\]\.angular_frequency: expected a )"
               R"(number, got 'fast'$)");
  expect_error("type: sum_of_sines\nforce:\n  - {omega: 1}\n",
               R"(unknown key \(known here: amplitude, angular_frequency, phase\)$)");
}

TEST(DrydenKeys, BadValuesNameTheFileTheLineAndTheKey) {
  EXPECT_NE(build("type: dryden\nlevel: severe\naltitude: 10\ndrag: {drag_area: 0.02}\n"), nullptr);
  expect_error("type: dryden\naltitude: 0\n",
               R"(^d\.yaml:2: disturbances\[0\]\.altitude: must be > 0)");
  expect_error("type: dryden\nw20: -1\n", R"(^d\.yaml:2: disturbances\[0\]\.w20: must be >= 0)");
  expect_error("type: dryden\nlevel: light\nw20: 3\n",
               R"(^d\.yaml:3: disturbances\[0\]\.w20: give either level or w20, not both$)");
  expect_error("type: dryden\ndrag:\n  air_density: 0\n",
               R"(^d\.yaml:3: disturbances\[0\]\.drag\.air_density: must be > 0)");
  expect_error("type: dryden\ndrag: {linear_coefficient: -0.1}\n",
               R"(^d\.yaml:2: disturbances\[0\]\.drag\.linear_coefficient: must be >= 0)");
  expect_error("type: dryden\nmean_wnd: [1, 0, 0]\n",
               R"(unknown key \(known here: type, level, w20, altitude, mean_wind, airspeed, )"
               R"(min_airspeed, sample_time, drag\)$)");
}

TEST(DrydenParamsValidate, NamesTheParameterAndTheValue) {
  DrydenParams p;
  p.sample_time = 0.0;
  try {
    p.validate();
    ADD_FAILURE() << "a zero sample time was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "dryden.sample_time must be > 0, got 0");
  }
  DragParams drag;
  drag.drag_area = -1.0;
  try {
    drag.validate();
    ADD_FAILURE() << "a negative drag area was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "drag.drag_area must be >= 0, got -1");
  }
}

}  // namespace
}  // namespace wayguide::scenario
