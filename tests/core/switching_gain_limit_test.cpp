// The largest switching gain the inner loops tolerate (guidance/switching_gain_limit.hpp): the
// linearised x–y loop through the attitude loop, its rotor lag and the sampling's delay.
#include "wayguide/guidance/switching_gain_limit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace wayguide {
namespace {

TEST(SwitchingGainLimit, WithoutLagOrDelayIsTheRouthBound) {
  // s⁴ + K2 s³ + K1 s² + K1 (C1 + g) s + K1 C1 g with K1 = 60, K2 = 15, C1 = 1: Routh's array
  // by hand gives 4g² − 37g − 56 < 0, i.e. g < (37 + √2265)/8.
  LateralLoop loop;
  loop.rotor_time_constant = 0.0;
  loop.delay = 0.0;
  EXPECT_NEAR(lateral_switching_gain_limit(loop), (37.0 + std::sqrt(2265.0)) / 8.0, 1e-8);
}

TEST(SwitchingGainLimit, AtThePaperDefaultsIsNinePointFourPerSecond) {
  // K1 = 60, K2 = 15, C1 = 1, τ = 0.02 s, a half-step delay of 5 ms: g* = 9.42 1/s, so
  // κ1 < 0.763 m/s² at ε1 = 0.081 (the ceiling measured in the simulator, docs/guidance.md).
  const LateralLoop loop = LateralLoop::of(InnerLoopGains{}, Eigen::Vector2d(1.0, 1.0), 0.02, 0.01);
  const double g = lateral_switching_gain_limit(loop);
  EXPECT_NEAR(g, 9.4192, 1e-3);
  EXPECT_NEAR(0.081 * g, 0.763, 1e-3);
  EXPECT_TRUE(lateral_loop_stable(loop, 0, 0.99 * g));
  EXPECT_FALSE(lateral_loop_stable(loop, 0, 1.01 * g));
  // Each piece the reduced model leaves out lowers it.
  LateralLoop no_lag = loop;
  no_lag.rotor_time_constant = 0.0;
  LateralLoop no_delay = loop;
  no_delay.delay = 0.0;
  EXPECT_GT(lateral_switching_gain_limit(no_lag), g);
  EXPECT_GT(lateral_switching_gain_limit(no_delay), g);
}

TEST(SwitchingGainLimit, TheSlowerAxisSetsIt) {
  LateralLoop loop;
  const double both = lateral_switching_gain_limit(loop);
  loop.attitude_stiffness.y() = 30.0;  // a slower roll than pitch
  const double slower = lateral_switching_gain_limit(loop);
  EXPECT_LT(slower, both);
  LateralLoop y_only;
  y_only.attitude_stiffness = Eigen::Vector2d(30.0, 30.0);
  EXPECT_DOUBLE_EQ(slower, lateral_switching_gain_limit(y_only));
}

TEST(SwitchingGainLimit, RejectsGainsThatAreNotPositiveAndFinite) {
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    LateralLoop loop;
    loop.attitude_stiffness.x() = bad;
    EXPECT_THROW((void)lateral_switching_gain_limit(loop), std::invalid_argument) << bad;
    loop = LateralLoop{};
    loop.C1.y() = bad;
    EXPECT_THROW((void)lateral_switching_gain_limit(loop), std::invalid_argument) << bad;
  }
  LateralLoop loop;
  loop.delay = -0.01;
  EXPECT_THROW((void)lateral_switching_gain_limit(loop), std::invalid_argument);
}

}  // namespace
}  // namespace wayguide
