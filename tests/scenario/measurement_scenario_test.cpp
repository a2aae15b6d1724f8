// The scenario's `measurement:` section, the measured columns of timeseries.csv, and
// kappa0_from_rho's per-channel bounds and plausibility check.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <sstream>

#include "../config_error.hpp"
#include "wayguide/app/results.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/guidance/agsmc.hpp"
#include "wayguide/scenario/guidance_registry.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide::scenario {

using app::guidance_context;
using app::measured_timeseries_columns;
using app::run_guidance;
using app::timeseries_columns;
using app::TimeseriesRecorder;
using config::ConfigError;
using config::YamlMap;
namespace {

// The paper scenario with its waypoints and defaults, plus `extra` at the top level.
Scenario paper_plus(const std::string& extra) {
  return parse_scenario(
      "seed: 1\nwaypoints:\n  list:\n    - [0, 0, 1, pi/6]\n    - [0, 1, 1, pi/6]\n"
      "    - [1, 1, 1, pi/6]\n    - [1, 0, 1, pi/6]\n    - [1, 0, 0, pi/6]\n"
      "disturbances:\n  - type: sinusoid\n    force: {amplitude: [0.2, 0.2, 0.2], "
      "angular_frequency: [1, 1, 1], phase: [0, 0, 0]}\n    torque: {amplitude: [0.01, 0.01, "
      "0.01], angular_frequency: [2, 2, 2], phase: [0, 0, 0]}\n" +
          extra,
      "meas.yaml");
}

void expect_error(const std::string& extra, const std::string& pattern) {
  testing::expect_config_error([&] { (void)paper_plus(extra); }, extra, pattern);
}

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream l(line);
    std::string c;
    while (std::getline(l, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

TEST(MeasurementScenario, NegativeNoiseIsAnErrorNamingFileLineAndKey) {
  expect_error("measurement:\n  position_noise: 0.01\n  velocity_noise: -0.02\n",
               R"(^meas\.yaml:\d+: measurement\.velocity_noise: must be >= 0, got -0\.02)");
}

TEST(MeasurementScenario, NaNNoiseAndUnknownKeysAreErrors) {
  expect_error("measurement: {heading_noise: .nan}\n",
               R"(^meas\.yaml:\d+: measurement\.heading_noise)");
  expect_error("measurement: {position_nois: 0.01}\n",
               R"(^meas\.yaml:\d+: measurement\.position_nois: unknown key)");
}

TEST(MeasurementScenario, IsIdealByDefault) {
  EXPECT_TRUE(paper_scenario().measurement.ideal());
  const Scenario sc = paper_plus("measurement: {position_noise: 0.01, delay: 0.02}\n");
  EXPECT_EQ(sc.measurement.position_noise, 0.01);
  EXPECT_EQ(sc.measurement.delay, 0.02);
}

TEST(MeasurementScenario, TimeseriesRecordsWhatTheGuidanceSawOnlyWhenOn) {
  const GuidanceRegistry registry = GuidanceRegistry::with_core_laws();
  Scenario sc = paper_plus("measurement: {position_noise: 0.01, velocity_noise: 0.02}\n");
  sc.sim.end.duration = 10.0;
  TimeseriesRecorder noisy;
  run_guidance(sc, "agsmc", registry, &noisy);
  const auto rows = parse_csv(noisy.csv());
  const auto& header = rows.front();
  const std::size_t n = timeseries_columns().size();
  ASSERT_EQ(header.size(), n + measured_timeseries_columns().size());
  EXPECT_EQ(header[n], "measured_r_x");
  EXPECT_EQ(header.back(), "measured_psi_dot");
  // The measured position is the truth plus noise of the σ asked for; the heading is noiseless.
  double sum2 = 0.0, heading_err = 0.0;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const double e = std::stod(rows[k][n]) - std::stod(rows[k][1]);
    sum2 += e * e;
    heading_err =
        std::max(heading_err, std::abs(std::stod(rows[k][n + 6]) - std::stod(rows[k][9])));
  }
  EXPECT_NEAR(std::sqrt(sum2 / static_cast<double>(rows.size() - 1)), 0.01, 0.001);
  EXPECT_LT(heading_err, 1e-9);

  sc.measurement = MeasurementParams{};
  TimeseriesRecorder ideal;
  run_guidance(sc, "agsmc", registry, &ideal);
  EXPECT_EQ(parse_csv(ideal.csv()).front().size(), n);
}

TEST(MeasurementScenario, NoiseChangesTheFlightAndTheSeedReproducesIt) {
  const GuidanceRegistry registry = GuidanceRegistry::with_core_laws();
  Scenario sc = paper_plus("measurement: {position_noise: 0.01}\n");
  sc.sim.end.duration = 5.0;
  TimeseriesRecorder a, b, ideal;
  run_guidance(sc, "agsmc", registry, &a);
  run_guidance(sc, "agsmc", registry, &b);
  EXPECT_EQ(a.csv(), b.csv());
  Scenario clean = sc;
  clean.measurement = MeasurementParams{};
  run_guidance(clean, "agsmc", registry, &ideal);
  EXPECT_NE(parse_csv(a.csv())[200][1], parse_csv(ideal.csv())[200][1]);
}

// ---- kappa0_from_rho -------------------------------------------------------------------------

Eigen::Vector3d kappa0_of(const std::string& params, const GuidanceContext& ctx) {
  const GuidanceRegistry registry = GuidanceRegistry::with_core_laws();
  const YAML::Node node = YAML::Load(params);
  YamlMap map(node, "k.yaml", "guidance.agsmc");
  std::unique_ptr<Guidance> g = registry.build("agsmc", map, ctx);
  return dynamic_cast<AgsmcGuidance&>(*g).params().kappa0;
}

GuidanceContext paper_context() { return guidance_context(paper_scenario()); }

TEST(Kappa0FromRho, UsesEachChannelsOwnBound) {
  GuidanceContext ctx = paper_context();
  ctx.model.stiffness << 3.0, 4.0, 2.0, 5.0;
  ctx.rho_hat = 0.5;
  ctx.channel_rho_hat << 0.1, 0.2, 0.05, 0.02;
  // κ1(0) = 1.28 m/s² lies past the stability limit: a law whose gain can come down flies it,
  // the paper's monotonic law is refused (tests/campaign/envelope_test.cpp).
  const Eigen::Vector3d k =
      kappa0_of("{adaptation: increase_decrease, kappa0_from_rho: {margin: 1.5}}", ctx);
  EXPECT_NEAR(k[0], 1.5 * std::hypot(3.0 * 0.1, 4.0 * 0.2), 1e-12);
  EXPECT_NEAR(k[1], 1.5 * 2.0 * 0.05, 1e-12);
  EXPECT_NEAR(k[2], 1.5 * 5.0 * 0.02, 1e-12);
}

TEST(Kappa0FromRho, OneBoundUsesTheInducedNormOfB1) {
  GuidanceContext ctx = paper_context();
  ctx.model.stiffness << 3.0, 4.0, 2.0, 5.0;
  ctx.channel_rho_hat << 0.1, 0.2, 0.05, 0.02;  // a given rho takes precedence over these
  const Eigen::Vector3d k = kappa0_of("kappa0_from_rho: {rho: 0.1}", ctx);
  EXPECT_NEAR(k[0], 4.0 * 0.1, 1e-12);  // ‖diag(3, 4)‖₂ = 4
  EXPECT_NEAR(k[1], 2.0 * 0.1, 1e-12);
  EXPECT_NEAR(k[2], 5.0 * 0.1, 1e-12);
}

TEST(Kappa0FromRho, AnImplausibleKappaIsAnErrorThatSaysWhy) {
  const GuidanceContext ctx = paper_context();
  try {
    kappa0_of("kappa0_from_rho: {rho: 4.0}", ctx);  // κ1 = 12 m/s² > g
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(std::regex_search(
        e.what(), std::regex(R"(^k\.yaml:.*kappa0_from_rho.*implausible.*kappa1\(0\) = 12)")))
        << e.what();
  }
  // κ2 beyond what the rotors add to hover: 4·1e-5·900² = 32.4 N on 1 kg leaves 22.6 m/s²; g is
  // the tighter limit here, since κ2 ≥ g cuts the thrust to zero on a downward switch.
  GuidanceContext vertical = ctx;
  vertical.channel_rho_hat << 0.01, 0.01, 3.5, 0.01;  // κ2 = 10.5 m/s²
  try {
    kappa0_of("kappa0_from_rho: {margin: 1.0}", vertical);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex(R"(implausible.*kappa2\(0\) = 10\.5)")))
        << e.what();
  }
  GuidanceContext unknown = ctx;
  unknown.rho_hat = -1.0;
  EXPECT_THROW(kappa0_of("kappa0_from_rho: {margin: 1.0}", unknown), ConfigError);
}

}  // namespace
}  // namespace wayguide::scenario
