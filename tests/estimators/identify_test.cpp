#include <gtest/gtest.h>

#include "synthetic.hpp"
#include "wayguide/estimators/identify.hpp"
#include "wayguide/estimators/preprocess.hpp"

namespace wayguide::estimators {
namespace {

using testing::make_synthetic_flight;
using testing::paper_parameters;
using testing::SyntheticFlight;

SyntheticFlight paper_flight() {
  SyntheticFlight s;
  s.truth = {paper_parameters(3.0, 4.5), paper_parameters(2.5, 4.0), paper_parameters(4.0, 5.0),
             paper_parameters(3.0, 4.5)};
  return s;
}

TEST(Identification, RecoversPaperGainsFromNoisyReducedModelLogWithin1Percent) {
  const SyntheticFlight s = paper_flight();
  const FlightRecord log = make_synthetic_flight(s);
  const auto [id, val] = split_for_validation(log, 0.3);
  IdentifyOptions o;
  const Identification fit = identify(id, val, o);
  for (int c = 0; c < 4; ++c) {
    const auto& ch = fit.channels[c];
    for (int i : {kStiffness, kDamping}) {
      const double truth = s.truth[c][i];
      const double value = ch.value[i];
      const double se = ch.standard_error[i];
      SCOPED_TRACE(ch.name + " " + parameter_name(i));
      EXPECT_NEAR(value, truth, 0.01 * truth);
      ASSERT_TRUE(std::isfinite(se));
      EXPECT_GT(se, 0.0);
      EXPECT_LE(std::abs(value - truth), 1.96 * se) << "truth outside the 95 % interval";
    }
    // The output error is the measurement noise and nothing more.
    EXPECT_NEAR(ch.rms_residual, s.position_noise, 0.1 * s.position_noise);
    EXPECT_LT(ch.validation.nrmse_tracking_error, 0.05);
  }
}

// A closed-loop log: a weak excitation and a disturbance whose image the logged setpoint holds
// (the setpoint cancels 90 % of it), as a guidance that rejects it logs.
SyntheticFlight rejected_disturbance_flight() {
  SyntheticFlight s = paper_flight();
  s.duration = 40.0;
  s.amplitude = Eigen::Vector4d::Constant(0.1);
  s.disturbance_amplitude = 0.1;
  s.disturbance_frequency = 1.3;
  s.disturbance_rejection = 0.9;
  return s;
}

TEST(Identification, TheGainsAloneAreBiasedWhenTheSetpointCancelsADisturbance) {
  const SyntheticFlight s = rejected_disturbance_flight();
  const auto [id, val] = split_for_validation(make_synthetic_flight(s), 0.3);
  const Identification fit = identify(id, val, IdentifyOptions{});
  // Without a disturbance model, the cancelled disturbance reads as a wrong input gain, or leaves
  // the gain undetermined. (The test below shows the disturbance model is what mends it.)
  for (int c = 0; c < 3; ++c) {
    const ChannelFit& ch = fit.channels[c];
    SCOPED_TRACE(ch.name);
    if (!ch.identified) continue;
    EXPECT_GT(std::abs(ch.value[kStiffness] / s.truth[c][kStiffness] - 1.0), 0.1);
  }
  EXPECT_TRUE(fit.channels[0].identified);  // at least one biased channel to show
}

TEST(Identification, ADisturbanceModelRemovesTheBiasAndFindsTheDisturbance) {
  const SyntheticFlight s = rejected_disturbance_flight();
  const auto [id, val] = split_for_validation(make_synthetic_flight(s), 0.3);
  IdentifyOptions o;
  o.disturbance_sinusoids = 1;
  const Identification fit = identify(id, val, o);
  for (int c = 0; c < 4; ++c) {
    const ChannelFit& ch = fit.channels[c];
    SCOPED_TRACE(ch.name);
    ASSERT_TRUE(ch.identified) << ch.reason;
    for (int i : {kStiffness, kDamping}) {
      EXPECT_NEAR(ch.value[i], s.truth[c][i], 0.05 * s.truth[c][i]) << parameter_name(i);
      EXPECT_LE(std::abs(ch.value[i] - s.truth[c][i]), 3.0 * ch.standard_error[i])
          << parameter_name(i);
    }
    ASSERT_TRUE(ch.disturbance_model.has_value());
    const DisturbanceModel& d = *ch.disturbance_model;
    ASSERT_EQ(d.sinusoids.size(), 1u);
    EXPECT_NEAR(d.sinusoids[0].angular_frequency, s.disturbance_frequency, 0.01);
    EXPECT_NEAR(d.sinusoids[0].amplitude, s.disturbance_amplitude, 0.05 * s.disturbance_amplitude);
    EXPECT_NEAR(d.offset, 0.0, 0.01);
    // The first fit, kept for comparison, is the biased one.
    EXPECT_NE(d.stiffness_without, ch.value[kStiffness]);
    // What is left is the sensor noise.
    EXPECT_NEAR(ch.rms_residual, s.position_noise, 0.15 * s.position_noise);
  }
}

TEST(Identification, TheDisturbanceModelsSizeIsChecked) {
  for (int n : {-1, kMaxDisturbanceSinusoids + 1}) {
    IdentifyOptions o;
    o.disturbance_sinusoids = n;
    try {
      o.validate();
      ADD_FAILURE() << n << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("disturbance_sinusoids must be in [0, 8], got " +
                                           std::to_string(n)),
                std::string::npos)
          << e.what();
    }
  }
}

// A low-pass cutoff at or past the log's Nyquist frequency filters nothing: refused, naming the
// option, the frequency and the log's step (1e308 Hz was accepted and moved ρ̂ threefold).
TEST(Identification, ACutoffPastTheLogsNyquistFrequencyIsRefused) {
  SyntheticFlight s = paper_flight();
  s.duration = 12.0;
  const auto [id, val] = split_for_validation(make_synthetic_flight(s), 0.3);
  const double nyquist = 0.5 / (id.t(1) - id.t(0));
  for (const double cutoff : {1e308, nyquist}) {
    IdentifyOptions o;
    o.disturbance_cutoff_hz = cutoff;
    try {
      (void)identify(id, val, o);
      ADD_FAILURE() << cutoff << " Hz accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("disturbance_cutoff_hz ("), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("must be below the log's Nyquist frequency"),
                std::string::npos)
          << e.what();
    }
  }
  IdentifyOptions o;
  o.smoothing_cutoff_hz = 2.0 * nyquist;
  EXPECT_THROW((void)identify(id, val, o), std::invalid_argument);
}

}  // namespace
}  // namespace wayguide::estimators
