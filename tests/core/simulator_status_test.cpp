// How a run's status reports a guidance that fell back on most of its solver decisions.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "wayguide/guidance/agsmc.hpp"
#include "wayguide/scenario/scenario.hpp"
#include "wayguide/sim/disturbances.hpp"
#include "wayguide/sim/simulator.hpp"

namespace wayguide {
namespace {

/// Commands the reference (as the unsupervised law) and claims `fallbacks` of every
/// `decisions` solver decisions fell back.
class ReportingGuidance final : public Guidance {
 public:
  ReportingGuidance(std::size_t fallbacks, std::size_t decisions)
      : fallbacks_(fallbacks), decisions_(decisions) {}
  void reset(const GuidanceInput& /*initial*/) override {}
  GuidanceCommand update(const GuidanceInput& input) override {
    GuidanceCommand c;
    c.position_g = input.reference.eta.head<3>();
    c.heading = input.reference.eta[3];
    return c;
  }
  std::string name() const override { return "reporting"; }
  GuidanceHealth health() const override { return {decisions_, fallbacks_}; }

 private:
  std::size_t fallbacks_, decisions_;
};

SimulationConfig short_mission() {
  SimulationConfig c;
  c.waypoints = {{Vector3(0.0, 0.0, 0.05), 0.0}};
  c.end.duration = 2.0;
  return c;
}

TEST(MissionStatus, DegradedIsWrittenDegraded) {
  EXPECT_STREQ(to_string(MissionStatus::Degraded), "degraded");
}

TEST(MissionStatus, MostlyFallingBackIsDegradedWithTheCountAndTheOutcome) {
  const SimulationConfig c = short_mission();
  NoDisturbance none;
  ReportingGuidance fine(10, 100), degraded(51, 100);
  const RunResult ok = simulate(c, fine, none);
  ASSERT_EQ(ok.status, MissionStatus::Completed) << ok.reason;
  const RunResult bad = simulate(c, degraded, none);
  EXPECT_EQ(bad.status, MissionStatus::Degraded);
  EXPECT_NE(bad.reason.find("51 of 100"), std::string::npos) << bad.reason;
  EXPECT_NE(bad.reason.find("max_fallback_fraction"), std::string::npos) << bad.reason;
  EXPECT_NE(bad.reason.find("otherwise completed"), std::string::npos) << bad.reason;
  // The flight itself is the same: only the verdict differs.
  EXPECT_EQ(bad.metrics.rms_tracking_error_m, ok.metrics.rms_tracking_error_m);
}

TEST(MissionStatus, TheFallbackThresholdIsAParameter) {
  SimulationConfig c = short_mission();
  NoDisturbance none;
  ReportingGuidance half(50, 100);
  EXPECT_EQ(simulate(c, half, none).status, MissionStatus::Completed);  // not more than half
  c.divergence.max_fallback_fraction = 0.4;
  EXPECT_EQ(simulate(c, half, none).status, MissionStatus::Degraded);
  c.divergence.max_fallback_fraction = 1.0;
  ReportingGuidance all(100, 100);
  EXPECT_EQ(simulate(c, all, none).status, MissionStatus::Completed);
  c.divergence.max_fallback_fraction = 1.5;
  EXPECT_THROW(simulate(c, all, none), std::invalid_argument);
  c.divergence.max_fallback_fraction = std::nan("");
  EXPECT_THROW(simulate(c, all, none), std::invalid_argument);
}

TEST(MissionStatus, ALawWithoutASolverIsNeverDegraded) {
  const SimulationConfig c = short_mission();
  NoDisturbance none;
  UnsupervisedGuidance unsupervised;
  EXPECT_EQ(unsupervised.health().decisions, 0u);
  EXPECT_EQ(simulate(c, unsupervised, none).status, MissionStatus::Completed);
}

TEST(MissionStatus, TheScenarioReadsTheThresholdAndRejectsABadOneByLineAndKey) {
  const std::string base = "waypoints: {list: [[0, 0, 1, 0]]}\ndivergence:\n  max_tilt: 1.3\n";
  EXPECT_EQ(scenario::parse_scenario(base, "ok.yaml").sim.divergence.max_fallback_fraction, 0.5);
  EXPECT_EQ(scenario::parse_scenario(base + "  max_fallback_fraction: 0.25\n", "ok.yaml")
                .sim.divergence.max_fallback_fraction,
            0.25);
  for (const char* bad : {"1.5", "-0.1", ".nan"}) {
    try {
      scenario::parse_scenario(base + "  max_fallback_fraction: " + bad + "\n", "bad.yaml");
      ADD_FAILURE() << "no error for " << bad;
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.yaml:4: divergence.max_fallback_fraction"),
                std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace wayguide
