// Standard errors that hold when the residuals are not white, the whiteness test, and the
// per-channel outcome (identified or not, gains at a bound) of the identification.
#include <gtest/gtest.h>

#include "synthetic.hpp"
#include "wayguide/estimators/identify.hpp"
#include "wayguide/estimators/preprocess.hpp"

namespace wayguide::estimators {
namespace {

using testing::make_synthetic_flight;
using testing::paper_parameters;
using testing::SyntheticFlight;

struct Coverage {
  int robust = 0;
  int white = 0;
  int total = 0;
};

/// How often the 95 % interval of k and c holds the truth, over `seeds` logs of all four
/// channels.
Coverage coverage(double ar1, int seeds, Identification* example = nullptr) {
  Coverage cov;
  for (int seed = 1; seed <= seeds; ++seed) {
    SyntheticFlight s;
    s.truth = {paper_parameters(3.0, 4.5), paper_parameters(2.5, 4.0), paper_parameters(4.0, 5.0),
               paper_parameters(3.0, 4.5)};
    s.duration = 40.0;
    s.seed = static_cast<std::uint64_t>(seed);
    s.position_noise = 0.01;
    s.position_noise_ar1 = ar1;
    const auto [id, val] = split_for_validation(make_synthetic_flight(s), 0.3);
    const Identification fit = identify(id, val, IdentifyOptions{});
    if (example != nullptr && seed == 1) *example = fit;
    for (int c = 0; c < 4; ++c) {
      const ChannelFit& ch = fit.channels[c];
      for (int i : {kStiffness, kDamping}) {
        const double err = std::abs(ch.value[i] - s.truth[c][i]);
        cov.robust += err <= 1.96 * ch.standard_error[i];
        cov.white += err <= 1.96 * ch.standard_error_white[i];
        ++cov.total;
      }
    }
  }
  return cov;
}

// Position noise with a correlation time of 0.2 s (AR(1), 0.95 per 10 ms sample): the white
// standard errors are several times too small, the Newey–West ones hold the truth about as
// often as they say.
TEST(IdentificationUncertainty, StandardErrorsCoverTheTruthUnderColouredNoise) {
  Identification example;
  const Coverage cov = coverage(0.95, 12, &example);
  const double robust = static_cast<double>(cov.robust) / cov.total;
  const double white = static_cast<double>(cov.white) / cov.total;
  std::cout << "coverage of the 95 % intervals over " << cov.total << " gains: Newey-West "
            << robust << ", white " << white << "\n";
  EXPECT_GE(robust, 0.85);
  EXPECT_LT(white, 0.75);
  // The whiteness test says so.
  for (const ChannelFit& ch : example.channels) {
    EXPECT_FALSE(ch.whiteness.white()) << ch.name << " lag-1 " << ch.whiteness.lag1;
    EXPECT_GT(ch.standard_error[kStiffness], 2.0 * ch.standard_error_white[kStiffness]);
  }
}

TEST(IdentificationUncertainty, WhiteNoiseKeepsTheWhiteStandardErrors) {
  Identification example;
  const Coverage cov = coverage(0.0, 6, &example);
  EXPECT_GE(static_cast<double>(cov.robust) / cov.total, 0.85);
  for (const ChannelFit& ch : example.channels) {
    EXPECT_TRUE(ch.whiteness.white()) << ch.name << " lag-1 " << ch.whiteness.lag1;
    EXPECT_NEAR(ch.standard_error[kStiffness], ch.standard_error_white[kStiffness],
                0.35 * ch.standard_error_white[kStiffness]);
  }
}

// A channel stiffer than the stiffness's upper bound (k = 3e4 against 1e4): the fit presses on
// the bound, and the channel is refused, naming it, while the others are identified.
TEST(IdentificationPerChannel, AStiffnessAtItsUpperBoundLeavesThatChannelUnidentified) {
  SyntheticFlight s;
  s.truth = {paper_parameters(3.0, 4.5), paper_parameters(3.0, 4.5), paper_parameters(3.0e4, 400.0),
             paper_parameters(3.0, 4.5)};
  s.duration = 30.0;
  const auto [id, val] = split_for_validation(make_synthetic_flight(s), 0.3);
  const Identification fit = identify(id, val, IdentifyOptions{});
  EXPECT_TRUE(fit.channels[0].identified);
  EXPECT_TRUE(fit.channels[1].identified);
  EXPECT_TRUE(fit.channels[3].identified);
  const ChannelFit& z = fit.channels[2];
  ASSERT_FALSE(z.identified);
  EXPECT_NE(z.reason.find("stiffness ran to its upper bound"), std::string::npos) << z.reason;
  bool warned = false;
  for (const auto& w : fit.warnings) warned = warned || w.find("channel z not identified") == 0;
  EXPECT_TRUE(warned);
  // ρ̂ stands for the identified channels.
  EXPECT_TRUE(std::isfinite(fit.disturbance.rho));
}

TEST(IdentificationPerChannel, NoChannelIdentifiedIsAnErrorNamingEach) {
  SyntheticFlight s;
  s.truth.fill(paper_parameters(3.0e4, 400.0));
  s.duration = 20.0;
  const auto [id, val] = split_for_validation(make_synthetic_flight(s), 0.3);
  try {
    (void)identify(id, val, IdentifyOptions{});
    FAIL() << "identified a model";
  } catch (const IdentificationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no channel could be identified"), std::string::npos) << what;
    EXPECT_NE(what.find("channel heading:"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace wayguide::estimators
