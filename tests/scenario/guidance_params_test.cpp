// The guidance laws' parameters as the registry reads them from guidance.<name>: their field
// lists give every key, rule and default; a bad value is an error naming the file, the line and
// the key.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../config_error.hpp"
#include "wayguide/guidance/agsmc.hpp"
#include "wayguide/guidance/super_twisting.hpp"
#include "wayguide/scenario/guidance_registry.hpp"

namespace wayguide::scenario {

using config::ConfigError;
using config::YamlMap;
namespace {

std::unique_ptr<Guidance> build(const std::string& law, const std::string& params) {
  const GuidanceRegistry registry = GuidanceRegistry::with_core_laws();
  const YAML::Node node = config::parse_yaml_text(params, "g.yaml");
  YamlMap map(node, "g.yaml", "guidance." + law);
  return registry.build(law, map, GuidanceContext{});
}

AgsmcParams agsmc_params(const std::string& law, const std::string& params) {
  const std::unique_ptr<Guidance> g = build(law, params);
  return dynamic_cast<AgsmcGuidance&>(*g).params();
}

void expect_error(const std::string& law, const std::string& params, const std::string& pattern) {
  testing::expect_config_error([&] { (void)build(law, params); }, law + ": " + params, pattern);
}

TEST(AgsmcParamsReader, AbsentKeysKeepTheStructsDefaults) {
  const AgsmcParams read = agsmc_params("agsmc", "{}");
  const AgsmcParams defaults;
  EXPECT_EQ(read.C1, defaults.C1);
  EXPECT_EQ(read.lambda, defaults.lambda);
  EXPECT_EQ(read.gamma, defaults.gamma);
  EXPECT_EQ(read.kappa0, defaults.kappa0);
  EXPECT_EQ(read.epsilon, defaults.epsilon);
  EXPECT_EQ(read.saturation, defaults.saturation);
  EXPECT_EQ(read.global, defaults.global);
}

TEST(AgsmcParamsReader, ReadsEveryKeyOverThePreset) {
  const AgsmcParams a =
      agsmc_params("agsmc_unit",
                   "C1: [2, 3]\nC2: 4\nC3: 5\nlambda: 6\ngamma: [0, 1, 2]\nkappa0: 0.5\n"
                   "epsilon: [0.1, 0.2, 0.3]\nglobal: false\n");
  EXPECT_EQ(a.C1, Eigen::Vector2d(2.0, 3.0));
  EXPECT_EQ(a.C2, 4.0);
  EXPECT_EQ(a.C3, 5.0);
  EXPECT_EQ(a.lambda, Eigen::Vector3d::Constant(6.0));
  EXPECT_EQ(a.gamma, Eigen::Vector3d(0.0, 1.0, 2.0));
  EXPECT_EQ(a.kappa0, Eigen::Vector3d::Constant(0.5));
  EXPECT_EQ(a.epsilon, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(a.saturation, SaturationMode::UnitVector);  // the preset's
  EXPECT_FALSE(a.global);
  EXPECT_EQ(agsmc_params("agsmc_unit", "saturation: componentwise").saturation,
            SaturationMode::Componentwise);
  EXPECT_FALSE(agsmc_params("asmc", "{}").global);
}

TEST(AgsmcParamsReader, BadValuesNameTheFileTheLineAndTheKey) {
  expect_error("agsmc", "C2: 1\nC1: [1, -1]\n",
               R"(^g\.yaml:2: guidance\.agsmc\.C1: entry 1 must be > 0, got -1$)");
  expect_error("agsmc", "lambda: [1, 0, 1]",
               R"(^g\.yaml:1: guidance\.agsmc\.lambda: entry 1 must be > 0, got 0$)");
  expect_error("asmc", "C1: 1\ngamma: [1, -1, 1]\n",
               R"(^g\.yaml:2: guidance\.asmc\.gamma: entry 1 must be >= 0, got -1$)");
  expect_error("agsmc", "C1: 1\nC2: 1\nkappa0: [0, 0, -0.5]\n",
               R"(^g\.yaml:3: guidance\.agsmc\.kappa0: entry 2 must be >= 0, got -0\.5$)");
  expect_error("agsmc", "epsilon: 0",
               R"(^g\.yaml:1: guidance\.agsmc\.epsilon: entry 0 must be > 0, got 0$)");
  expect_error("agsmc", "saturation: both",
               R"(^g\.yaml:1: guidance\.agsmc\.saturation: must be one of componentwise, )"
               R"(unit_vector, got 'both'$)");
  // The keys in the order they are read: the bound first, so that kappa0 overrides it.
  expect_error("agsmc", "bogus: 1",
               R"(^g\.yaml:1: guidance\.agsmc\.bogus: unknown key \(known here: known_bound, C1, )"
               R"(C2, C3, lambda, gamma, kappa0, epsilon, saturation, global, adaptation, )"
               R"(kappa_min, leakage, kappa_max, kappa1_ceiling, kappa0_from_rho\)$)");
}

TEST(KnownBoundReader, GivesKappa0FromTheBoundAndTheMass) {
  // GuidanceContext{}: m = 1 kg. The defaults: F = 0.2 N, τ = 0.01 N m, J33 = 0.03, margin 1.2.
  const KnownDisturbanceBound d;
  const Eigen::Vector3d k = agsmc_params("smc_fixed", "{}").kappa0;
  EXPECT_EQ(
      k, d.margin * Eigen::Vector3d(std::sqrt(2.0) * d.force, d.force, d.torque / d.yaw_inertia));
  const Eigen::Vector3d given =
      agsmc_params("agsmc", "known_bound: {force: 0.5, torque: 0.03, margin: 2}").kappa0;
  EXPECT_EQ(given, 2.0 * Eigen::Vector3d(std::sqrt(2.0) * 0.5, 0.5, 0.03 / d.yaw_inertia));
  // kappa0 is read after the bound, and overrides it.
  EXPECT_EQ(agsmc_params("smc_fixed", "kappa0: 0.25").kappa0, Eigen::Vector3d::Constant(0.25));
}

TEST(KnownBoundReader, BadValuesNameTheFileTheLineAndTheKey) {
  expect_error("smc_fixed", "known_bound:\n  torque: 0.1\n  force: -1\n",
               R"(^g\.yaml:3: guidance\.smc_fixed\.known_bound\.force: must be >= 0, got -1$)");
  expect_error("agsmc", "known_bound: {yaw_inertia: 0}",
               R"(^g\.yaml:1: guidance\.agsmc\.known_bound\.yaw_inertia: must be > 0, got 0$)");
  expect_error("agsmc", "known_bound: {extra: 1}",
               R"(^g\.yaml:1: guidance\.agsmc\.known_bound\.extra: unknown key \(known here: )"
               R"(force, torque, yaw_inertia, margin\)$)");
}

TEST(AgsmcParamsValidate, NamesTheParameterAndTheValue) {
  AgsmcParams p;
  p.gamma[1] = -1.0;
  try {
    p.validate();
    ADD_FAILURE() << "a negative gamma was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "agsmc.gamma[1] must be >= 0, got -1");
  }
  AgsmcParams q;
  q.C1.y() = 0.0;
  try {
    q.validate();
    ADD_FAILURE() << "a zero C1 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "agsmc.C1[1] must be > 0, got 0");
  }
}

TEST(SuperTwistingParamsReader, BadValuesNameTheFileTheLineAndTheKey) {
  EXPECT_NE(build("super_twisting", "alpha0: 1.5\nalpha_max: [2, 3, 4]\nmu: 0.02\n"), nullptr);
  expect_error("super_twisting", "C1: 1\nmu: [0.1, 0, 0.1]\n",
               R"(^g\.yaml:2: guidance\.super_twisting\.mu: entry 1 must be > 0, got 0$)");
  expect_error(
      "super_twisting", "alpha_rate: -1",
      R"(^g\.yaml:1: guidance\.super_twisting\.alpha_rate: entry 0 must be >= 0, got -1$)");
  // The rule that ties alpha0 and alpha_max to alpha_min is validate()'s, at the section.
  expect_error("super_twisting", "alpha_min: 3",
               R"(^g\.yaml:1: guidance\.super_twisting: super_twisting\.alpha_max\[0\] must be )"
               R"(>= alpha_min, got 2$)");
  expect_error("super_twisting", "alpha0: 0.1",
               R"(^g\.yaml:1: guidance\.super_twisting: super_twisting\.alpha0\[0\] must be in )"
               R"(\[alpha_min, alpha_max\], got 0\.1$)");
  expect_error("super_twisting", "bogus: 1",
               R"(unknown key \(known here: C1, C2, C3, lambda, global, alpha0, alpha_min, )"
               R"(alpha_max, alpha_rate, mu, beta_epsilon, beta_offset\)$)");
}

TEST(SuperTwistingParamsValidate, NamesTheParameterAndTheValue) {
  SuperTwistingParams p;
  p.beta_epsilon[2] = 0.0;
  try {
    p.validate();
    ADD_FAILURE() << "a zero beta_epsilon was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "super_twisting.beta_epsilon[2] must be > 0, got 0");
  }
  SuperTwistingParams q;
  q.alpha_max[1] = 0.1;
  try {
    q.validate();
    ADD_FAILURE() << "a ceiling below the floor was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "super_twisting.alpha_max[1] must be >= alpha_min, got 0.1");
  }
}

}  // namespace
}  // namespace wayguide::scenario
