#include <gtest/gtest.h>
#include <unistd.h>

#include "synthetic.hpp"
#include "wayguide/estimators/identify.hpp"
#include "wayguide/estimators/preprocess.hpp"
#include "wayguide/estimators/report.hpp"
#include "wayguide/guidance/excitation.hpp"
#include "wayguide/scenario/model_file.hpp"

#include <filesystem>

namespace wayguide::estimators {
namespace {

using testing::make_synthetic_flight;
using testing::SyntheticFlight;

ParameterVector pid_with_lag() {
  ParameterVector p{};
  p[kStiffness] = 7.0;
  p[kDamping] = 7.0;
  p[kIntegral] = 0.5;
  p[kVelocityFeedforward] = 7.0;
  p[kAccelerationFeedforward] = 1.0;
  p[kDelay] = 0.04;
  p[kLag] = 0.08;
  return p;
}

TEST(Identification, RecoversFeedforwardIntegralDelayAndLag) {
  SyntheticFlight s;
  s.model = {ModelStructure::FeedforwardIntegral, true, true};
  for (auto& t : s.truth) t = pid_with_lag();
  s.duration = 40.0;
  s.position_noise = 0.002;
  s.velocity_noise = 0.005;
  const FlightRecord log = make_synthetic_flight(s);
  // The setpoint's derivatives are given, as the ACSL log has them: here its PRBS has none
  // except at the steps, so the feed-forward terms are identified from them alone. Use the
  // numerical derivative instead (the reader's fallback).
  const auto [id, val] = split_for_validation(log, 0.3);
  IdentifyOptions o;
  o.model = s.model;
  const Identification fit = identify(id, val, o);
  const auto& x = fit.channels[0];
  EXPECT_NEAR(x.value[kStiffness], 7.0, 0.35);
  EXPECT_NEAR(x.value[kDamping], 7.0, 0.35);
  EXPECT_NEAR(x.value[kDelay], 0.04, 0.01);
  EXPECT_NEAR(x.value[kLag], 0.08, 0.015);
  EXPECT_LT(x.validation.nrmse_tracking_error, 0.2);
  for (int i = 0; i < kParameterCount; ++i) EXPECT_TRUE(x.estimated[i]);
}

// --model auto: the twelve structures, and the selection that finds the one that made the log.
const StructureCandidate& chosen(const StructureSelection& sel) {
  return sel.candidates.at(sel.chosen);
}

TEST(StructureSelection, TriesTwelveStructuresSimplestFirst) {
  const std::vector<ModelOptions> all = candidate_structures();
  ASSERT_EQ(all.size(), 12u);
  EXPECT_EQ(describe(all.front()), "paper");
  EXPECT_EQ(describe(all[3]), "paper+delay+lag");
  EXPECT_EQ(describe(all.back()), "feedforward-integral+delay+lag");
}

TEST(StructureSelection, FindsTheLagThatMadeTheLog) {
  SyntheticFlight s;
  s.model = {ModelStructure::Paper, false, true};
  for (auto& t : s.truth) {
    t = testing::paper_parameters(4.0, 4.0);
    t[kLag] = 0.3;
  }
  s.duration = 20.0;
  const FlightRecord log = make_synthetic_flight(s);
  const auto [id, val] = split_for_validation(log, 0.3);
  StructureSelection sel;
  const Identification fit = identify_best_structure(id, val, IdentifyOptions{}, sel);
  ASSERT_EQ(sel.candidates.size(), 12u);
  const StructureCandidate& best = chosen(sel);
  EXPECT_TRUE(fit.model.lag) << describe(fit.model);
  EXPECT_TRUE(best.model.lag);
  EXPECT_EQ(best.identified_channels, 4);
  // The chosen one is the smallest criterion among those with the most channels.
  for (const StructureCandidate& c : sel.candidates) {
    if (c.fitted && c.identified_channels == best.identified_channels) {
      EXPECT_LE(best.criterion, c.criterion) << describe(c.model);
    }
  }
  // Without the lag, the structure that made the log predicts the validation part worse.
  const StructureCandidate& paper = sel.candidates.front();
  ASSERT_TRUE(paper.fitted) << paper.reason;
  EXPECT_GT(paper.nrmse_tracking_error[0], best.nrmse_tracking_error[0]);
  EXPECT_NEAR(fit.channels[0].value[kLag], 0.3, 0.05);
}

// A log the paper structure made, k = 3, c = 4.5 in every channel, split for validation.
std::pair<FlightRecord, FlightRecord> paper_log(double seconds) {
  SyntheticFlight s;
  for (auto& t : s.truth) t = testing::paper_parameters(3.0, 4.5);
  s.duration = seconds;
  return split_for_validation(make_synthetic_flight(s), 0.3);
}

TEST(StructureSelection, KeepsThePaperStructureWhenItMadeTheLog) {
  const auto [id, val] = paper_log(20.0);
  StructureSelection sel;
  const Identification fit = identify_best_structure(id, val, IdentifyOptions{}, sel);
  // A lag or delay the log does not have only fits noise: the criterion's penalty (p ln N)
  // keeps the two gains alone.
  EXPECT_EQ(describe(fit.model), "paper");
  EXPECT_NEAR(fit.channels[0].value[kStiffness], 3.0, 0.15);
}

// The candidates are fitted on threads, each into its own row: the table and the model are the
// same, bit for bit, at any thread count.
TEST(StructureSelection, TheTableAndTheModelAreTheSameAtAnyThreadCount) {
  const auto [id, val] = paper_log(15.0);
  // The paper structure's four variants and one disturbance line: five candidates, on one
  // thread and on three.
  const std::vector<ModelOptions> all = candidate_structures();
  const std::vector<ModelOptions> structures(all.begin(), all.begin() + 4);
  IdentifyOptions one;
  one.max_disturbance_sinusoids = 1;
  IdentifyOptions three = one;
  three.jobs = 3;
  StructureSelection sel1;
  StructureSelection sel3;
  const Identification fit1 = identify_best_structure(id, val, one, sel1, structures);
  const Identification fit3 = identify_best_structure(id, val, three, sel3, structures);
  EXPECT_EQ(sel1.candidates.size(), 5u);
  ASSERT_EQ(sel1.candidates.size(), sel3.candidates.size());
  EXPECT_EQ(sel1.chosen, sel3.chosen);
  for (std::size_t i = 0; i < sel1.candidates.size(); ++i) {
    const StructureCandidate& a = sel1.candidates[i];
    const StructureCandidate& b = sel3.candidates[i];
    EXPECT_EQ(describe(a.model), describe(b.model));
    EXPECT_EQ(a.fitted, b.fitted);
    EXPECT_EQ(a.reason, b.reason);
    if (a.fitted) EXPECT_EQ(a.criterion, b.criterion) << describe(a.model);
  }
  for (int c = 0; c < 4; ++c) {
    for (int i = 0; i < kParameterCount; ++i) {
      EXPECT_EQ(fit1.channels[c].value[i], fit3.channels[c].value[i]);
      if (fit1.channels[c].estimated[i]) {
        EXPECT_EQ(fit1.channels[c].standard_error[i], fit3.channels[c].standard_error[i]);
      }
    }
  }
  EXPECT_EQ(fit1.disturbance.rho, fit3.disturbance.rho);
  IdentifyOptions none;
  none.jobs = 0;
  EXPECT_THROW(identify_best_structure(id, val, none, sel1), std::invalid_argument);
}

// A parameter whose optimum is on its bound (a delay of zero in a log without one) is held there
// once the solve reaches it, instead of being projected back onto it step after step: the fit
// takes a few iterations, not tens (the plain bounded solve took 55, 38 and 48 on three of
// these channels), and ends exactly on the bound.
TEST(Identification, AParameterWhoseOptimumIsOnItsBoundIsHeldThereInAFewIterations) {
  const auto [id, val] = paper_log(15.0);
  IdentifyOptions o;
  o.model = {ModelStructure::Paper, true, false};
  const Identification fit = identify(id, val, o);
  int on_bound = 0;
  for (const ChannelFit& ch : fit.channels) {
    ASSERT_TRUE(ch.identified) << ch.name << ": " << ch.reason;
    EXPECT_LE(ch.iterations, 12) << ch.name << ": " << ch.solver_report;
    EXPECT_NEAR(ch.value[kStiffness], 3.0, 0.3) << ch.name;
    on_bound += ch.value[kDelay] == 0.0 ? 1 : 0;
  }
  EXPECT_GE(on_bound, 2);
}

TEST(Identification, LogShorterThanOneShootingSegmentIsAnError) {
  SyntheticFlight s;
  s.duration = 3.0;
  const FlightRecord log = make_synthetic_flight(s);
  const auto [id, val] = split_for_validation(log, 0.3);
  IdentifyOptions o;
  EXPECT_THROW(identify(id, val, o), LogError);
}

TEST(Identification, NonUniformRecordIsAnError) {
  SyntheticFlight s;
  s.duration = 20.0;
  FlightRecord log = make_synthetic_flight(s);
  log.t(100) += 0.004;
  const auto [id, val] = split_for_validation(log, 0.3);
  try {
    identify(id, val, IdentifyOptions{});
    FAIL() << "expected a LogError";
  } catch (const LogError& e) {
    EXPECT_NE(std::string(e.what()).find("uniformly"), std::string::npos);
  }
}

TEST(ModelFile, WrittenModelReadsBackThroughTheScenarioReader) {
  SyntheticFlight s;
  s.truth = {testing::paper_parameters(3.0, 4.5), testing::paper_parameters(2.0, 3.0),
             testing::paper_parameters(4.0, 5.0), testing::paper_parameters(3.5, 4.0)};
  s.duration = 30.0;
  s.disturbance_amplitude = 0.05;
  const FlightRecord log = make_synthetic_flight(s);
  const auto [id, val] = split_for_validation(log, 0.3);
  IdentifyOptions o;
  o.fit_disturbance_sinusoid = true;
  const Identification fit = identify(id, val, o);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("wayguide_model_file_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  write_outputs(dir.string(), render_outputs(fit, {"synthetic.csv", "csv", ""}));
  const scenario::IdentifiedModel m = scenario::load_model_file((dir / "model.yaml").string());
  for (int c = 0; c < 4; ++c) {
    EXPECT_NEAR(m.gains.stiffness[c], fit.channels[c].value[kStiffness], 1e-8);
    EXPECT_NEAR(m.gains.damping[c], fit.channels[c].value[kDamping], 1e-8);
  }
  EXPECT_NEAR(m.rho, fit.disturbance.rho, 1e-8);
  EXPECT_TRUE(std::filesystem::exists(dir / "validation.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "disturbance.csv"));
  // The figures are the command's plotting script's, not the library's.
  EXPECT_FALSE(std::filesystem::exists(dir / "figures"));
  // The input-referred sinusoid 0.05 sin(t) on every channel is what d̂ finds.
  const auto& sx = fit.channels[0].disturbance_sinusoid;
  ASSERT_TRUE(sx.has_value());
  EXPECT_NEAR(sx->amplitude, 0.05, 0.01);
  EXPECT_NEAR(sx->angular_frequency, 1.0, 0.05);
  std::filesystem::remove_all(dir);
}

TEST(ExcitationGuidance, IsDeterministicBoundedAndSeeded) {
  ExcitationParams p;
  p.centre_at_first_waypoint = false;
  ExcitationGuidance a(p), b(p);
  ExcitationParams q = p;
  q.seed = 2;
  ExcitationGuidance c(q);
  GuidanceInput in;
  a.reset(in);
  b.reset(in);
  c.reset(in);
  bool differs = false;
  for (int k = 0; k < 4000; ++k) {
    in.t = 0.01 * k;
    const GuidanceCommand ua = a.update(in), ub = b.update(in), uc = c.update(in);
    ASSERT_EQ(ua.position_g, ub.position_g);
    ASSERT_LE((ua.position_g - p.centre.head<3>()).cwiseAbs().maxCoeff(), 0.1 + 1e-12);
    differs = differs || ua.position_g != uc.position_g;
    if (in.t < p.start_time) ASSERT_EQ(ua.position_g, p.centre.head<3>());
  }
  EXPECT_TRUE(differs);
}

// A hold of 1e-300 s overflowed the PRBS clock's conversion: the sequence never switched.
TEST(ExcitationGuidance, APrbsHoldBelowAMillisecondIsRefused) {
  for (const double hold : {1e-300, 1e-4, 0.0}) {
    ExcitationParams p;
    p.prbs_hold = hold;
    try {
      ExcitationGuidance g(p);
      ADD_FAILURE() << hold << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("prbs_hold"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(">= 0.001 s"), std::string::npos) << e.what();
    }
  }
}

TEST(ExcitationGuidance, RejectsABadParameterNamingIt) {
  ExcitationParams p;
  p.chirp_f1 = 0.01;
  try {
    ExcitationGuidance g(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("chirp_f1"), std::string::npos);
  }
}

}  // namespace
}  // namespace wayguide::estimators
