#include <gtest/gtest.h>

#include <Eigen/Core>

#include "wayguide/math/rk4.hpp"

namespace wayguide {
namespace {

TEST(Rk4, OneStepIsTheFourthOrderTaylorPolynomial) {
  // ẋ = λ x: one RK4 step multiplies by 1 + z + z²/2 + z³/6 + z⁴/24, z = λ h.
  const double lambda = -1.3, h = 0.2, z = lambda * h;
  const Eigen::Vector2d x0(1.0, -2.0);
  const Eigen::Vector2d x1 =
      rk4_step(x0, h, [&](int, const Eigen::Vector2d& x) -> Eigen::Vector2d { return lambda * x; });
  const double gain = 1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0;
  EXPECT_NEAR(x1[0], gain * x0[0], 1e-15);
  EXPECT_NEAR(x1[1], gain * x0[1], 1e-15);
}

TEST(Rk4, EvaluatesTheStagesAtTheirNodes) {
  // ẋ = t (from the stage's node): exact for a polynomial of degree ≤ 4, x(h) = h²/2.
  const double t0 = 1.0, h = 0.5;
  const double node[4] = {0.0, 0.5, 0.5, 1.0};
  const Eigen::Matrix<double, 1, 1> x1 =
      rk4_step(Eigen::Matrix<double, 1, 1>::Zero().eval(), h,
               [&](int stage, const Eigen::Matrix<double, 1, 1>&) {
                 return Eigen::Matrix<double, 1, 1>::Constant(t0 + node[stage] * h).eval();
               });
  EXPECT_NEAR(x1[0], t0 * h + h * h / 2.0, 1e-15);
}

}  // namespace
}  // namespace wayguide
