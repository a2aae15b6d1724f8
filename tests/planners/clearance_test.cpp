#include <gtest/gtest.h>

#include <random>

#include "wayguide/planners/clearance.hpp"

namespace wayguide::planners {
namespace {

Environment mixed_environment() {
  Environment env;
  env.obstacles.push_back(BoxObstacle{Vector3(1, 1, 0), Vector3(2, 3, 2)});
  env.obstacles.push_back(CylinderObstacle{Eigen::Vector2d(4, 4), 0.5, 0.0, 3.0});
  env.obstacles.push_back(SphereObstacle{Vector3(2, 5, 1.5), 0.7});
  env.vehicle_radius = 0.2;
  return env;
}

double sampled_minimum(const Environment& env, const Vector3& a, const Vector3& b) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 20000; ++k)
    best = std::min(best, env.clearance(a + (k / 20000.0) * (b - a)));
  return best;
}

TEST(SegmentClearance, IsALowerBoundWithinTheResolutionOfTheSampledMinimum) {
  const Environment env = mixed_environment();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 6.0);
  for (int k = 0; k < 200; ++k) {
    const Vector3 a(u(rng), u(rng), 0.5 * u(rng) + 1.0);
    const Vector3 b(u(rng), u(rng), 0.5 * u(rng) + 1.0);
    const double bound = segment_clearance(env, a, b, 1e-3);
    const double sampled = sampled_minimum(env, a, b);
    EXPECT_LE(bound, sampled + 1e-9) << "segment " << k;
    // Sampling at 20000 points overestimates the minimum by at most length/40000.
    EXPECT_GE(bound, sampled - 1e-3 - (b - a).norm() / 40000.0) << "segment " << k;
  }
}

TEST(SegmentClearance, SeesAnObstacleBetweenTwoFarEndpoints) {
  const Environment env = mixed_environment();
  // Both ends are far from the cylinder; the middle passes through it.
  const Vector3 a(4, -3, 1), b(4, 10, 1);
  EXPECT_GT(env.clearance(a), 4.0);
  EXPECT_GT(env.clearance(b), 4.0);
  EXPECT_LT(segment_clearance(env, a, b, 1e-3), -0.4);
  EXPECT_FALSE(segment_is_clear(env, a, b, 0.0, 1e-3));
  EXPECT_TRUE(segment_is_clear(env, Vector3(5, 0, 1), Vector3(5, 8, 1), 0.25, 1e-3));
  EXPECT_FALSE(segment_is_clear(env, Vector3(5, 0, 1), Vector3(5, 8, 1), 0.35, 1e-3));
}

TEST(SegmentClearance, IsInfiniteWithoutObstacles) {
  Environment env;
  EXPECT_TRUE(std::isinf(segment_clearance(env, Vector3::Zero(), Vector3::Ones(), 1e-3)));
  EXPECT_TRUE(segment_is_clear(env, Vector3::Zero(), Vector3::Ones(), 1.0, 1e-3));
}

}  // namespace
}  // namespace wayguide::planners
