// The paper's scenario end to end (docs/model.md §7: what a faithful run looks like).
#include <gtest/gtest.h>

#include <cmath>

#include "wayguide/app/results.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide {
namespace {

class Recorder final : public StepObserver {
 public:
  void on_step(const StepRecord& r) override { rows.push_back(r); }
  std::vector<StepRecord> rows;
};

struct PaperRuns {
  PaperRuns() {
    const scenario::Scenario sc = scenario::paper_scenario();
    const scenario::GuidanceRegistry registry = scenario::GuidanceRegistry::with_core_laws();
    agsmc = app::run_guidance(sc, "agsmc", registry, &agsmc_log);
    unsupervised = app::run_guidance(sc, "unsupervised", registry, &unsupervised_log);
  }
  RunResult agsmc, unsupervised;
  Recorder agsmc_log, unsupervised_log;
};

const PaperRuns& runs() {
  static const PaperRuns r;
  return r;
}

TEST(PaperScenario, BothGuidanceLawsReachAllFiveWaypoints) {
  for (const RunResult* r : {&runs().agsmc, &runs().unsupervised}) {
    EXPECT_EQ(r->status, MissionStatus::Completed) << r->reason;
    EXPECT_EQ(r->metrics.waypoints_reached, 5u);
    EXPECT_EQ(r->metrics.steps, 4000u);
  }
}

// κ of a step of the AGSMC's flight (its signal list is static: it outlives the flight).
Eigen::Vector3d kappa(const StepRecord& r) {
  return {signal_value(*r.signal_info, r.signals, "kappa1"),
          signal_value(*r.signal_info, r.signals, "kappa2"),
          signal_value(*r.signal_info, r.signals, "kappa3")};
}

TEST(PaperScenario, SwitchingGainsSettle) {
  const auto& rows = runs().agsmc_log.rows;
  const StepRecord& at30 = rows[3000];
  const StepRecord& last = rows.back();
  EXPECT_EQ(kappa(at30), kappa(last));     // no change in the last 10 s
  EXPECT_GT(kappa(last).minCoeff(), 0.0);  // but they did adapt
}

TEST(PaperScenario, AgsmcTracksAtLeastThreeTimesBetterAfterTheFirstWaypoint) {
  const double agsmc = runs().agsmc.metrics.rms_tracking_error_after_first_waypoint_m;
  const double unsupervised = runs().unsupervised.metrics.rms_tracking_error_after_first_waypoint_m;
  EXPECT_LE(agsmc, unsupervised / 3.0) << agsmc << " vs " << unsupervised;
}

TEST(PaperScenario, HorizontalCommandsAreContinuousWhileAltitudeAndHeadingSwitch) {
  const auto& rows = runs().agsmc_log.rows;
  double max_jump_xy = 0.0, max_jump_z = 0.0, max_jump_psi = 0.0;
  for (std::size_t k = 1001; k < rows.size(); ++k) {  // after the adaptation phase
    const GuidanceCommand& a = rows[k - 1].command;
    const GuidanceCommand& b = rows[k].command;
    max_jump_xy = std::max(max_jump_xy,
                           (b.position_g.head<2>() - a.position_g.head<2>()).cwiseAbs().maxCoeff());
    max_jump_z = std::max(max_jump_z, std::abs(b.position_g.z() - a.position_g.z()));
    max_jump_psi = std::max(max_jump_psi, std::abs(b.heading - a.heading));
  }
  // Switching of sign(s) moves r̄3 by 2κ2/K3,33 and ψ̄ by 2κ3/K1,33 in one step; r̄1,2 move
  // by no more than the smooth reference does plus the boundary-layer slope.
  const Eigen::Vector3d k = kappa(rows.back());
  EXPECT_LT(max_jump_xy, 0.01);
  EXPECT_GT(max_jump_z, 0.9 * 2.0 * k[1] / 3.0);
  EXPECT_GT(max_jump_psi, 0.9 * 2.0 * k[2] / 3.0);
}

TEST(PaperScenario, FasterReferenceMakesTheAgsmcDivergeAndTheFilesHoldNoNaN) {
  scenario::Scenario sc = scenario::paper_scenario();
  sc.sim.reference.pole = 2.0;
  const scenario::GuidanceRegistry registry = scenario::GuidanceRegistry::with_core_laws();
  app::TimeseriesRecorder recorder;
  const RunResult r = app::run_guidance(sc, "agsmc", registry, &recorder);
  EXPECT_EQ(r.status, MissionStatus::Diverged) << r.reason;
  EXPECT_LT(r.metrics.flight_time_s, 40.0);
  const std::string csv = recorder.csv();
  const std::string json = app::metrics_json(sc.name, "agsmc", sc.sim.seed, r, false).dump();
  for (const std::string* text : {&csv, &json}) {
    EXPECT_EQ(text->find("nan"), std::string::npos);
    EXPECT_EQ(text->find("inf"), std::string::npos);
  }
  EXPECT_GT(recorder.rows(), 100u);  // the log up to the divergence is kept
}

TEST(PaperScenario, DisturbanceBeyondTheVehicleEndsDiverged) {
  scenario::Scenario sc = scenario::paper_scenario();
  sc.disturbances =
      YAML::Load("[{type: constant, force: [0, 0, -30]}]");  // 3 g down, max thrust 32 N
  const scenario::GuidanceRegistry registry = scenario::GuidanceRegistry::with_core_laws();
  const RunResult r = app::run_guidance(sc, "agsmc", registry);
  EXPECT_EQ(r.status, MissionStatus::Diverged) << r.reason;
  EXPECT_TRUE(std::isfinite(r.metrics.rms_tracking_error_m));
}

TEST(PaperScenario, SameSeedGivesBitIdenticalResults) {
  const scenario::Scenario sc = scenario::paper_scenario();
  const scenario::GuidanceRegistry registry = scenario::GuidanceRegistry::with_core_laws();
  app::TimeseriesRecorder a, b;
  const RunResult ra = app::run_guidance(sc, "agsmc", registry, &a);
  const RunResult rb = app::run_guidance(sc, "agsmc", registry, &b);
  EXPECT_EQ(a.csv(), b.csv());
  EXPECT_EQ(app::metrics_json(sc.name, "agsmc", 1, ra, true).dump(),
            app::metrics_json(sc.name, "agsmc", 1, rb, true).dump());
}

}  // namespace
}  // namespace wayguide
