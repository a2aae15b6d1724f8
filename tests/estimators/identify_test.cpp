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

}  // namespace
}  // namespace wayguide::estimators
