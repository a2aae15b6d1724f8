#include <cctype>
// Contract tests that every registered guidance law passes, and the paper scenario end to end for
// each law this issue adds.
#include <gtest/gtest.h>

#include <cmath>

#include "commands.hpp"
#include "example_law/test_laws.hpp"
#include "wayguide/app/run.hpp"
#include "wayguide/app/signal_columns.hpp"
#include "wayguide/guidance/super_twisting.hpp"
#include "wayguide/scenario/scenario.hpp"

namespace wayguide {
namespace {

// A reference and measurement sequence that exercises every channel: the vehicle lags a moving
// reference and oscillates about it.
GuidanceInput input_at(int k) {
  GuidanceInput in;
  in.t = 0.01 * k;
  const double t = in.t;
  in.reference.eta << 0.3 * std::sin(0.5 * t), 0.2 * t, 1.0 - std::exp(-t), 0.5 * std::sin(t);
  in.reference.eta_dot << 0.15 * std::cos(0.5 * t), 0.2, std::exp(-t), 0.5 * std::cos(t);
  in.reference.eta_ddot << -0.075 * std::sin(0.5 * t), 0.0, -std::exp(-t), -0.5 * std::sin(t);
  in.r_g =
      in.reference.eta.head<3>() + Vector3(0.05 * std::sin(3 * t), -0.04, 0.02 * std::cos(2 * t));
  in.v_g = in.reference.eta_dot.head<3>() +
           Vector3(0.15 * std::cos(3 * t), 0.01, -0.04 * std::sin(2 * t));
  in.heading = wrap_angle(in.reference.eta[3] + 0.02 * std::sin(5 * t));
  in.heading_rate = in.reference.eta_dot[3] + 0.1 * std::cos(5 * t);
  return in;
}

class EveryGuidanceLaw : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<Guidance> build() {
    scenario::Scenario sc = scenario::paper_scenario();
    YAML::Node params = sc.guidance_params[GetParam()];  // non-const: absent reads as empty
    config::YamlMap map(params, sc.file, "guidance." + GetParam());
    return registry_.build(GetParam(), map, app::guidance_context(sc));
  }
  scenario::GuidanceRegistry registry_ = testing::registry_with_test_laws();
};

TEST_P(EveryGuidanceLaw, GivesFiniteCommands) {
  auto g = build();
  g->reset(input_at(0));
  for (int k = 0; k < 500; ++k) {
    const GuidanceCommand c = g->update(input_at(k));
    ASSERT_TRUE(c.position_g.allFinite()) << GetParam() << " at step " << k;
    ASSERT_TRUE(std::isfinite(c.heading)) << GetParam() << " at step " << k;
  }
}

TEST_P(EveryGuidanceLaw, IsDeterministicAfterReset) {
  auto g = build();
  std::vector<GuidanceCommand> first;
  g->reset(input_at(0));
  for (int k = 0; k < 300; ++k) first.push_back(g->update(input_at(k)));
  g->reset(input_at(0));
  for (int k = 0; k < 300; ++k) {
    const GuidanceCommand c = g->update(input_at(k));
    ASSERT_EQ(c.position_g, first[k].position_g) << GetParam() << " at step " << k;
    ASSERT_EQ(c.heading, first[k].heading) << GetParam() << " at step " << k;
  }
}

TEST_P(EveryGuidanceLaw, HasItsRegisteredName) { EXPECT_EQ(build()->name(), GetParam()); }

TEST_P(EveryGuidanceLaw, DeclaresSignalsTheResultFilesCanHoldAndGivesAValueForEach) {
  auto g = build();
  EXPECT_NO_THROW(app::check_signals(GetParam(), g->signals()));
  g->reset(input_at(0));
  for (int k = 0; k < 100; ++k) {
    (void)g->update(input_at(k));
    const SignalValues v = g->signal_values();
    ASSERT_EQ(v.size, g->signals().size()) << GetParam() << " at step " << k;
    for (std::size_t i = 0; i < v.size; ++i)
      ASSERT_TRUE(std::isfinite(v.value[i])) << GetParam() << " " << g->signals()[i].name;
  }
}

TEST(CheckSignals, RefusesASignalTheFilesCannotHoldNamingTheLawAndTheSignal) {
  const auto refused = [](const std::vector<SignalInfo>& signals, const std::string& part) {
    try {
      app::check_signals("mine", signals);
      ADD_FAILURE() << "no exception for " << part;
    } catch (const std::logic_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("guidance law 'mine'"), std::string::npos) << what;
      EXPECT_NE(what.find(part), std::string::npos) << what;
    }
  };
  refused({{"r_x", "m", "clashes with the position"}}, "'r_x' has the name of a fixed column");
  refused({{"kappa1", "m", "κ in the wrong unit"}}, "'kappa1' is in 'm'");
  refused({{"a", "m", "one"}, {"a", "m", "two"}}, "'a' is declared twice");
  refused({{"a", "", "no unit"}}, "needs a name, a unit and a doc line");
  refused({{"g", "1", "a gain capped at 0", "beta", 0.0}}, "needs a cap > 0");
  EXPECT_NO_THROW(app::check_signals(
      "mine", {{"kappa1", "m/s^2", "κ1", "kappa"}, {"own", "rad", "a signal of its own"}}));
}

// Every law of the build, and the one the test binary registers (example_law/).
INSTANTIATE_TEST_SUITE_P(Registry, EveryGuidanceLaw,
                         ::testing::ValuesIn(testing::registry_with_test_laws().names()),
                         [](const auto& info) {
                           std::string name = info.param;  // "mpc-do" is no valid test name
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

// ---- the paper scenario end to end, for each law this issue adds ---------------------------

class NewLawOnPaperScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(NewLawOnPaperScenario, VisitsEveryWaypointAndBeatsUnsupervisedAfterTheFirst) {
  const scenario::Scenario sc = scenario::paper_scenario();
  const scenario::GuidanceRegistry registry = cli::make_registry();
  const RunResult law = app::run_guidance(sc, GetParam(), registry);
  const RunResult open = app::run_guidance(sc, "unsupervised", registry);
  EXPECT_EQ(law.status, MissionStatus::Completed) << law.reason;
  EXPECT_EQ(law.metrics.waypoints_reached, 5u);
  EXPECT_LT(law.metrics.rms_tracking_error_after_first_waypoint_m,
            0.5 * open.metrics.rms_tracking_error_after_first_waypoint_m);
  ASSERT_EQ(law.metrics.adaptive_gain_final.size(), 3u);
  for (double k : law.metrics.adaptive_gain_final) EXPECT_TRUE(std::isfinite(k));
}

INSTANTIATE_TEST_SUITE_P(Paper, NewLawOnPaperScenario,
                         ::testing::Values("asmc", "smc_fixed", "agsmc_unit", "super_twisting"),
                         [](const auto& info) { return info.param; });

TEST(FixedGainSmc, KeepsItsGainFromTheKnownBound) {
  const scenario::Scenario sc = scenario::paper_scenario();
  const RunResult r = app::run_guidance(sc, "smc_fixed", cli::make_registry());
  // 1.2 × (√2·0.2/1, 0.2/1, 0.01/0.03): never adapted.
  EXPECT_NEAR(r.metrics.adaptive_gain_final[0], 1.2 * std::sqrt(2.0) * 0.2, 1e-12);
  EXPECT_NEAR(r.metrics.adaptive_gain_final[1], 1.2 * 0.2, 1e-12);
  EXPECT_NEAR(r.metrics.adaptive_gain_final[2], 1.2 * 0.01 / 0.03, 1e-12);
}

TEST(ConventionalAsmc, EqualsAgsmcWhenTheFlightStartsOnItsReference) {
  // From rest on the reference σ(0) = 0, so the global term e^{−λt}σ(0) vanishes identically.
  const scenario::Scenario sc = scenario::paper_scenario();
  const auto registry = cli::make_registry();
  const RunResult a = app::run_guidance(sc, "agsmc", registry);
  const RunResult b = app::run_guidance(sc, "asmc", registry);
  EXPECT_EQ(a.metrics.rms_tracking_error_m, b.metrics.rms_tracking_error_m);
}

TEST(SuperTwistingGuidance, CommandsAreContinuousWhereTheAgsmcSwitches) {
  // The z and heading commands of the AGSMC switch (sign); the super-twisting integrates the
  // discontinuity, so its total variation is far smaller.
  const scenario::Scenario sc = scenario::paper_scenario();
  const auto registry = cli::make_registry();
  const RunResult st = app::run_guidance(sc, "super_twisting", registry);
  const RunResult ag = app::run_guidance(sc, "agsmc", registry);
  EXPECT_LT(st.metrics.command_total_variation[2], 0.2 * ag.metrics.command_total_variation[2]);
  EXPECT_LT(st.metrics.command_total_variation[3], 0.2 * ag.metrics.command_total_variation[3]);
}

TEST(SuperTwistingParams, RejectsAGainAboveItsCeilingNamingIt) {
  SuperTwistingParams p;
  p.alpha0[1] = 5.0;
  try {
    p.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("alpha0[1]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wayguide
