// Where the paper's law breaks and what flies past it (docs/guidance.md, "Where the paper's law
// breaks"): the switching-gain limit measured in the simulator against the analysis, the lost
// flight's reason naming the gain, and the capped law flying the cases the paper's law loses.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "../config_error.hpp"
#include "../test_files.hpp"
#include "commands.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/guidance/switching_gain_limit.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide {
namespace {

namespace fs = std::filesystem;
using testing::read_file;
const fs::path kRepo = WAYGUIDE_REPO_DIR;

// The paper scenario's text with its top-level `section` (up to the next blank line) replaced.
std::string paper_with(const std::string& section, const std::string& replacement) {
  std::string text = read_file(kRepo / "experiments/paper/scenario.yaml");
  const auto at = text.find("\n" + section + ":");
  EXPECT_NE(at, std::string::npos) << section;
  auto end = text.find("\n\n", at + 1);
  if (end == std::string::npos) end = text.size();
  return text.replace(at + 1, end - at - 1, replacement);
}

// The RMS of ‖s1‖ over [from, to) s of an AGSMC flight.
class SlidingTail : public StepObserver {
 public:
  SlidingTail(double from, double to) : from_(from), to_(to) {}
  void on_step(const StepRecord& r) override {
    if (r.t < from_ || r.t >= to_) return;
    const double x = signal_value(*r.signal_info, r.signals, "s1_x");
    const double y = signal_value(*r.signal_info, r.signals, "s1_y");
    sum_ += x * x + y * y;
    ++n_;
  }
  double rms() const { return n_ ? std::sqrt(sum_ / static_cast<double>(n_)) : 0.0; }

 private:
  double from_, to_, sum_ = 0.0;
  std::size_t n_ = 0;
};

// The paper's mission without disturbance, κ1 held fixed (γ = 0): past the limit the x–y loop
// keeps oscillating through the attitude loop (a limit cycle that the saturation bounds); below
// it the oscillation the waypoints start dies out. Measured by bisection on κ1 with the
// simulator, the onset lies within 6 % of the linear analysis' ε1 g* = 0.763 m/s².
TEST(SwitchingGainLimit, MeasuredInTheSimulatorWhereTheAnalysisPutsIt) {
  const auto registry = cli::make_registry();
  const double limit = 0.081 * lateral_switching_gain_limit(LateralLoop::of(
                                   InnerLoopGains{}, Eigen::Vector2d(1.0, 1.0), 0.02, 0.01));
  const auto sustained = [&](double kappa1) {
    const scenario::Scenario sc =
        scenario::parse_scenario(paper_with("disturbances", "disturbances: []"), "limit.yaml");
    scenario::Scenario s = sc;
    YAML::Node params =
        YAML::Load("{agsmc: {gamma: [0, 0, 0], kappa0: [" + std::to_string(kappa1) + ", 0, 0]}}");
    s.guidance_params = params;
    SlidingTail tail(30.0, 40.0);
    (void)app::run_guidance(s, "agsmc", registry, &tail);
    return tail.rms() > 1e-2;  // m/s: a sustained oscillation, not a decaying one
  };
  double lo = 0.5 * limit, hi = 1.5 * limit;
  ASSERT_FALSE(sustained(lo));
  ASSERT_TRUE(sustained(hi));
  for (int i = 0; i < 6; ++i) {
    const double mid = 0.5 * (lo + hi);
    (sustained(mid) ? hi : lo) = mid;
  }
  const double measured = 0.5 * (lo + hi);
  RecordProperty("measured_kappa1_limit", std::to_string(measured));
  EXPECT_NEAR(measured / limit, 1.0, 0.06)
      << "measured " << measured << " m/s^2, analysis " << limit << " m/s^2";
}

// The QGroundControl square at PX4's default limits (3 m/s², 4 m/s³): the paper's law winds κ1
// up past the limit and loses the vehicle, and its reason says so; the capped law completes.
TEST(Envelope, SquareMissionAtPx4LimitsIsLostByThePaperLawAndFlownCapped) {
  const auto registry = cli::make_registry();
  const testing::TempDir dir("envelope-square");
  const fs::path file = dir.path() / "square.yaml";
  std::ofstream(file) << "name: square\nwaypoints:\n  from_mission: "
                      << (kRepo / "examples/missions/square_100m.plan").string()
                      << "\nreference: {max_speed: 5, max_acceleration: 3, max_jerk: 4}\n";
  const scenario::Scenario sc = scenario::load_scenario(file.string());
  const RunResult paper = app::run_guidance(sc, "agsmc", registry);
  const RunResult capped = app::run_guidance(sc, "agsmc_capped", registry);
  EXPECT_EQ(paper.status, MissionStatus::Diverged) << paper.reason;
  EXPECT_NE(paper.reason.find("the switching gain kappa1 passed the 0.763 m/s^2"),
            std::string::npos)
      << paper.reason;
  EXPECT_EQ(capped.status, MissionStatus::Completed) << capped.reason;
  EXPECT_EQ(capped.metrics.waypoints_reached, sc.sim.waypoints.size());
}

// A kilometre leg at 10 m/s, a loiter with a 90° turn, and back (experiments/envelope).
TEST(Envelope, LongLegWithALoiterAndATurnIsFlownCapped) {
  const auto registry = cli::make_registry();
  const scenario::Scenario sc =
      scenario::load_scenario((kRepo / "experiments/envelope/long_leg.yaml").string());
  const RunResult paper = app::run_guidance(sc, "agsmc", registry);
  const RunResult capped = app::run_guidance(sc, "agsmc_capped", registry);
  EXPECT_EQ(paper.status, MissionStatus::Diverged) << paper.reason;
  EXPECT_NE(paper.reason.find("kappa1 passed"), std::string::npos) << paper.reason;
  EXPECT_EQ(capped.status, MissionStatus::Completed) << capped.reason;
  EXPECT_EQ(capped.metrics.waypoints_reached, 5u);
}

// The paper scenario with a 0.3 N step on x and y from 12 s, and the paper scenario itself: the
// capped law completes, and where κ1 stays below its ceiling it is the paper's law bit for bit.
TEST(Envelope, CappedLawFliesAStepFromTwelveSecondsAndThePaperScenarioAsThePaperLaw) {
  const auto registry = cli::make_registry();
  const scenario::Scenario step =
      scenario::parse_scenario(paper_with("disturbances",
                                          "disturbances:\n  - type: sinusoid\n"
                                          "  - {type: step, start_time: 12, force: [0.3, 0.3, 0]}"),
                               "step.yaml");
  const RunResult capped = app::run_guidance(step, "agsmc_capped", registry);
  EXPECT_EQ(capped.status, MissionStatus::Completed) << capped.reason;
  const scenario::Scenario paper = scenario::paper_scenario();
  const RunResult a = app::run_guidance(paper, "agsmc", registry);
  const RunResult c = app::run_guidance(paper, "agsmc_capped", registry);
  EXPECT_EQ(c.status, MissionStatus::Completed);
  EXPECT_LE(c.metrics.rms_tracking_error_m, 1.1 * a.metrics.rms_tracking_error_m);
  EXPECT_EQ(c.metrics.rms_tracking_error_m, a.metrics.rms_tracking_error_m);  // κ1 ends at 0.50
}

// Started at a roll of 0.3 rad (σ(0) = 0 there: the global term cannot help), under the paper's
// disturbance with random phases: 20 of 20 seeds complete with the capped law; the paper's law
// loses most of them.
TEST(Envelope, TwentyOfTwentySeedsFromARollOfPointThreeRadianCapped) {
  const auto registry = cli::make_registry();
  int capped = 0, paper = 0;
  for (int seed = 1; seed <= 20; ++seed) {
    std::string text =
        paper_with("disturbances",
                   "disturbances:\n  - type: sum_of_sines\n    random_phases: true\n"
                   "    force: [{amplitude: [0.2, 0.2, 0.2], angular_frequency: 1}]\n"
                   "    torque: [{amplitude: [0.01, 0.01, 0.01], angular_frequency: 2}]");
    const std::string from = "  initial_heading: 0.0\n";
    text.insert(text.find(from) + from.size(), "  initial_attitude: [0.3, 0, 0]\n");
    text.replace(text.find("\nseed: 1\n"), 9, "\nseed: " + std::to_string(seed) + "\n");
    const scenario::Scenario sc = scenario::parse_scenario(text, "roll.yaml");
    capped += app::run_guidance(sc, "agsmc_capped", registry).status == MissionStatus::Completed;
    paper += app::run_guidance(sc, "agsmc", registry).status == MissionStatus::Completed;
  }
  EXPECT_EQ(capped, 20);
  EXPECT_LT(paper, 10);
}

// κ(0) from a bound past the limit, under a law that never lowers it, cannot fly: refused.
TEST(Envelope, KappaFromRhoPastTheStabilityLimitIsRefused) {
  const std::string text = paper_with(
      "guidance", "guidance:\n  laws: [agsmc]\n  agsmc:\n    kappa0_from_rho: {rho: 0.3}\n");
  const scenario::Scenario sc = scenario::parse_scenario(text, "rho.yaml");
  testing::expect_config_error(
      [&] { (void)app::run_guidance(sc, "agsmc", cli::make_registry()); }, text,
      R"(^rho\.yaml:\d+: guidance\.agsmc\.kappa0_from_rho: kappa1\(0\) = 0\.9 m/s\^2 exceeds )"
      R"(the 0\.763 m/s\^2 the inner loops tolerate)");
  // The same bound under a law whose gain comes down is flown.
  const std::string id = paper_with(
      "guidance", "guidance:\n  laws: [agsmc_id]\n  agsmc_id:\n    kappa0_from_rho: {rho: 0.3}\n");
  const scenario::Scenario sc_id = scenario::parse_scenario(id, "rho.yaml");
  EXPECT_NO_THROW((void)app::run_guidance(sc_id, "agsmc_id", cli::make_registry()));
}

}  // namespace
}  // namespace wayguide
