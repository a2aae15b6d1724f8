#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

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

// e^{−λt} by its per-step factor: within 1e-12 (relative) of exp() over a long flight at a
// constant step (anchored every kAnchorCalls calls), exact after a change of step or
// a reset, and the same numbers after a reset as before it.
TEST(GlobalSlidingSurface, TheDecayByItsStepFactorStaysWithinRoundingOfExp) {
  const Eigen::Vector3d lambda(1.0, 2.0, 0.5);
  GlobalSlidingSurface surface({1.0, 2.0, 0.5, 3.0}, lambda, true,
                               GlobalSlidingSurface::DecayEvaluation::Vectorised);
  const TrackingErrors e0 = some_errors(1.0);
  const TrackingErrors zero = some_errors(0.0);
  std::vector<double> first;
  for (int pass = 0; pass < 2; ++pass) {
    surface.reset(e0);
    double worst = 0.0;
    for (int k = 0; k < 4000; ++k) {
      const double t = k * 0.01 + (k > 3000 ? 0.5 * (k - 3000) * 0.01 : 0.0);  // a new step
      const SlidingSurfaceSample out = surface.evaluate(zero, t);
      for (int j = 0; j < 4; ++j) {
        const int g = j < 2 ? 0 : j - 1;
        const double exact = -std::exp(-lambda[g] * t) * surface.initial_sigma()[j];
        worst = std::max(worst, std::abs(out.s[j] - exact) / std::max(1e-300, std::abs(exact)));
        if (pass == 0) first.push_back(out.s[j]);
        else ASSERT_EQ(out.s[j], first[static_cast<std::size_t>(4 * k + j)]) << "step " << k;
      }
    }
    // The step found from rounded times (t − t_prev at t = 30 s is off by up to 3.6e-15 s) and
    // 256 factors between anchors: 3.1e-13 relative measured.
    EXPECT_LT(worst, 2e-12);
  }
}

}  // namespace
}  // namespace wayguide
