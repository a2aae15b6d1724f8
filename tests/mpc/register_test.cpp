#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include "wayguide/mpc/mpc_guidance.hpp"
#include "wayguide/mpc/register.hpp"

namespace wayguide::mpc {
namespace {

scenario::GuidanceContext context() {
  scenario::GuidanceContext ctx;
  ctx.max_total_thrust = 32.4;
  return ctx;
}

std::unique_ptr<Guidance> build(const std::string& name, const std::string& yaml) {
  scenario::GuidanceRegistry registry;
  register_mpc_guidance(registry);
  config::YamlMap map(YAML::Load(yaml), "scenario.yaml", "guidance." + name);
  return registry.build(name, map, context());
}

TEST(MpcRegistry, AddsBothVariants) {
  scenario::GuidanceRegistry registry;
  register_mpc_guidance(registry);
  EXPECT_TRUE(registry.contains("mpc"));
  EXPECT_TRUE(registry.contains("mpc-do"));
  // Ipopt's MUMPS holds one lock per process: campaigns fly these in worker processes.
  EXPECT_TRUE(registry.process_serialized("mpc"));
  EXPECT_TRUE(registry.process_serialized("mpc-do"));
  EXPECT_FALSE(scenario::GuidanceRegistry::with_core_laws().process_serialized("agsmc"));
}

TEST(MpcRegistry, BuildsWithDefaultsFromAnEmptyMapping) {
  const auto g = build("mpc", "{}");
  const auto* m = dynamic_cast<const MpcGuidance*>(g.get());
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->name(), "mpc");
  EXPECT_EQ(m->params().horizon, 20);
  EXPECT_DOUBLE_EQ(m->params().step, 0.05);
  EXPECT_FALSE(m->params().disturbance_observer);
  EXPECT_NEAR(m->params().constraints.max_thrust, 0.8 * 32.4, 1e-12);
  const auto d = build("mpc-do", "");
  EXPECT_TRUE(dynamic_cast<const MpcGuidance*>(d.get())->params().disturbance_observer);
}

TEST(MpcRegistry, ReadsNestedKeys) {
  const auto g = build("mpc-do",
                       "horizon: 10\nstep: 0.1\nweights: {terminal: 5, tracking: [1, 2, 3, 4]}\n"
                       "constraints: {max_tilt: 0.2, max_speed: 1.5}\n"
                       "solver: {max_iterations: 30, mu_strategy: adaptive}\n"
                       "observer: {disturbance_noise: 0.5}\n");
  const MpcParams& p = dynamic_cast<const MpcGuidance*>(g.get())->params();
  EXPECT_EQ(p.horizon, 10);
  EXPECT_DOUBLE_EQ(p.step, 0.1);
  EXPECT_DOUBLE_EQ(p.weights.terminal, 5.0);
  EXPECT_DOUBLE_EQ(p.weights.tracking[3], 4.0);
  EXPECT_DOUBLE_EQ(p.constraints.max_tilt, 0.2);
  EXPECT_DOUBLE_EQ(p.constraints.max_speed, 1.5);
  EXPECT_EQ(p.solver.max_iterations, 30);
  EXPECT_EQ(p.solver.mu_strategy, "adaptive");
  EXPECT_DOUBLE_EQ(p.observer.disturbance_noise[2], 0.5);
}

TEST(MpcRegistry, ReadsTheAttitudeLagAndThePauses) {
  const auto plain = build("mpc", "{}");
  const MpcParams& d = dynamic_cast<const MpcGuidance*>(plain.get())->params();
  EXPECT_FALSE(d.attitude_lag);
  EXPECT_EQ(dynamic_cast<const MpcGuidance*>(plain.get())->problem().state_size(), 8);
  EXPECT_EQ(d.weights.command_rate, Eigen::Vector4d(0.25, 0.25, 0.25, 0.05));
  const auto g = build("mpc",
                       "attitude_lag: true\nattitude_time_constant: 0.3\n"
                       "weights: {command_rate: [0.1, 0.1, 0.1, 0.02]}\n"
                       "solver: {max_consecutive_failures: 0, max_retry_interval: 4}\n");
  const auto* m = dynamic_cast<const MpcGuidance*>(g.get());
  EXPECT_TRUE(m->params().attitude_lag);
  EXPECT_DOUBLE_EQ(m->params().attitude_time_constant, 0.3);
  EXPECT_EQ(m->problem().state_size(), 10);
  EXPECT_NEAR(m->problem().command_rate_per_stage()[0], 0.1 / 0.05 / 0.05, 1e-12);
  EXPECT_EQ(m->params().solver.max_consecutive_failures, 0);
  EXPECT_EQ(m->params().solver.max_retry_interval, 4);
  for (const char* bad :
       {"attitude_time_constant: 0\n", "attitude_time_constant: .nan\n", "attitude_lag: 3\n",
        "solver: {max_retry_interval: 0}\n", "solver: {max_consecutive_failures: -1}\n"}) {
    try {
      build("mpc", bad);
      ADD_FAILURE() << "no error for " << bad;
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("scenario.yaml"), std::string::npos) << e.what();
    }
  }
}

TEST(MpcRegistry, RejectsAnUnknownKeyByName) {
  try {
    build("mpc", "weights: {tracking: 1, trackign: 2}\n");
    FAIL() << "no error for an unknown key";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("trackign"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("scenario.yaml"), std::string::npos) << e.what();
  }
  // The observer belongs to mpc-do only.
  EXPECT_THROW(build("mpc", "observer: {position_noise: 0.1}\n"), config::ConfigError);
}

TEST(MpcRegistry, RejectsBadValuesNamingTheField) {
  try {
    build("mpc", "step: 0.033\n");
    FAIL() << "no error for a step that is not a multiple of the guidance step";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mpc.step"), std::string::npos) << e.what();
  }
  EXPECT_THROW(build("mpc", "constraints: {max_thrust: 40}\n"), config::ConfigError);
  EXPECT_THROW(build("mpc", "constraints: {max_tilt: 2.0}\n"), config::ConfigError);
  EXPECT_THROW(build("mpc", "horizon: 0\n"), config::ConfigError);
}

std::string error_of(const std::string& name, const std::string& yaml) {
  try {
    build(name, yaml);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(MpcRegistry, FieldListsGiveFileLineAndKey) {
  // A rule of a field list: at the key's own line.
  EXPECT_EQ(error_of("mpc-do", "observer:\n  disturbance_noise: [1, 1, -1, 1]\n"),
            "scenario.yaml:2: guidance.mpc-do.observer.disturbance_noise: entry 2 must be >= 0, "
            "got -1");
  EXPECT_EQ(error_of("mpc-do", "observer: {position_noise: 0}"),
            "scenario.yaml:1: guidance.mpc-do.observer.position_noise: must be > 0, got 0");
  EXPECT_EQ(error_of("mpc", "step: 0.05\nweights:\n  tracking: [1, 1, 1, -1]\n"),
            "scenario.yaml:3: guidance.mpc.weights.tracking: entry 3 must be >= 0, got -1");
  EXPECT_EQ(error_of("mpc", "horizon: 10\nattitude_time_constant: -0.1\n"),
            "scenario.yaml:2: guidance.mpc.attitude_time_constant: must be > 0, got -0.1");
  // A rule beyond the list's: validate()'s, at the section.
  EXPECT_EQ(error_of("mpc", "weights: {terminal: 0.5}"),
            "scenario.yaml:1: guidance.mpc: mpc.weights.terminal must be >= 1, got 0.5");
  EXPECT_EQ(error_of("mpc", "constraints: {max_thrust: 40}"),
            "scenario.yaml:1: guidance.mpc.constraints.max_thrust: exceeds the rotors' total "
            "thrust 32.400000 N");
  // The keys in the order they are read.
  EXPECT_EQ(error_of("mpc", "constraints: {bogus: 1}"),
            "scenario.yaml:1: guidance.mpc.constraints.bogus: unknown key (known here: max_tilt, "
            "min_thrust, max_thrust, max_speed, max_command_offset, obstacle_margin, "
            "ignore_boxes)");
}

TEST(MpcParams, ValidateNamesTheFieldAndTheValue) {
  // A rule that narrows a field's own is told whole.
  MpcParams p;
  p.weights.terminal = 0.0;
  try {
    p.validate();
    ADD_FAILURE() << "a zero terminal weight was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "mpc.weights.terminal must be >= 1, got 0");
  }
  MpcParams q;
  q.constraints.max_tilt = -0.1;
  try {
    q.validate();
    ADD_FAILURE() << "a negative tilt limit was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "mpc.constraints.max_tilt must be in (0, 1.5) rad, got -0.1");
  }
  MpcParams r;
  r.observer.disturbance_noise[2] = -1.0;
  try {
    r.validate();
    ADD_FAILURE() << "a negative noise was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "mpc.observer.disturbance_noise[2] must be >= 0, got -1");
  }
}

}  // namespace
}  // namespace wayguide::mpc
