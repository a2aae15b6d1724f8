#include <gtest/gtest.h>

#include <cmath>

#include "wayguide/guidance/sliding_surface.hpp"

namespace wayguide {
namespace {

TrackingErrors some_errors(double scale) {
  TrackingErrors e;
  e.position = scale * Eigen::Vector4d(0.3, -0.2, 0.1, 0.05);
  e.rate = scale * Eigen::Vector4d(-0.1, 0.4, -0.3, 0.2);
  return e;
}

TEST(GlobalSlidingSurface, StartsAtZeroAndDecaysToSigma) {
  for (const auto decay : {GlobalSlidingSurface::DecayEvaluation::Vectorised,
                           GlobalSlidingSurface::DecayEvaluation::PerChannel}) {
    GlobalSlidingSurface surface({1.0, 2.0, 0.5, 3.0}, {1.0, 2.0, 0.5}, true, decay);
    const TrackingErrors e0 = some_errors(1.0);
    surface.reset(e0);
    const SlidingSurfaceSample at0 = surface.evaluate(e0, 0.0);
    EXPECT_EQ(at0.s, Eigen::Vector4d::Zero());  // the global term cancels σ(0)
    EXPECT_DOUBLE_EQ(at0.sigma[1], 2.0 * -0.2 + 0.4);
    // −Ṗσ(0) at t = 0 is λ σ(0), per group (x–y share λ1).
    EXPECT_DOUBLE_EQ(at0.global_rate[0], 1.0 * at0.sigma[0]);
    EXPECT_DOUBLE_EQ(at0.global_rate[1], 1.0 * at0.sigma[1]);
    EXPECT_DOUBLE_EQ(at0.global_rate[2], 2.0 * at0.sigma[2]);
    EXPECT_DOUBLE_EQ(at0.global_rate[3], 0.5 * at0.sigma[3]);

    const TrackingErrors e = some_errors(0.5);
    const SlidingSurfaceSample later = surface.evaluate(e, 2.0);
    for (int j = 0; j < 4; ++j) {
      const double lambda = j < 2 ? 1.0 : (j == 2 ? 2.0 : 0.5);
      EXPECT_NEAR(later.s[j], later.sigma[j] - std::exp(-lambda * 2.0) * at0.sigma[j], 1e-15);
    }
  }
}

TEST(GlobalSlidingSurface, WithoutTheGlobalTermIsSigma) {
  GlobalSlidingSurface surface({1.0, 1.0, 1.0, 1.0}, {1.0, 1.0, 1.0}, false,
                               GlobalSlidingSurface::DecayEvaluation::PerChannel);
  surface.reset(some_errors(1.0));
  const SlidingSurfaceSample out = surface.evaluate(some_errors(1.0), 0.0);
  EXPECT_EQ(out.s, out.sigma);
  EXPECT_EQ(out.global_rate, Eigen::Vector4d::Zero());
}

}  // namespace
}  // namespace wayguide
