#include <gtest/gtest.h>

#include <random>

#include "wayguide/math/rotation.hpp"
#include "wayguide/vehicle/plant.hpp"

namespace wayguide {
namespace {

TEST(Rotation, MatchesSpecTestVector) {
  const Matrix3 d = dcm_from_angles123(Vector3(0.3, -0.2, 1.1));
  EXPECT_NEAR(d(0, 0), 0.44455, 5e-5);
  EXPECT_NEAR(d(0, 1), 0.82477, 5e-5);
  EXPECT_NEAR(d(0, 2), 0.34946, 5e-5);
  EXPECT_NEAR(d(2, 0), -0.19867, 5e-5);
  EXPECT_NEAR(d(2, 1), -0.28963, 5e-5);
  EXPECT_NEAR(d(2, 2), 0.93629, 5e-5);
}

TEST(Rotation, ExpandedProductEqualsElementaryRotations) {
  const Vector3 a(0.7, -0.4, 2.5);
  const Matrix3 expected = frame_rotation3(a.z()) * frame_rotation2(a.y()) * frame_rotation1(a.x());
  EXPECT_LT((dcm_from_angles123(a) - expected).norm(), 1e-14);
}

TEST(Rotation, AnglesRoundTripThroughTheMatrix) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> any(-3.1, 3.1), tilt(-1.5, 1.5);
  for (int i = 0; i < 1000; ++i) {
    const Vector3 a(any(rng), tilt(rng), any(rng));
    EXPECT_LT((angles123_from_dcm(dcm_from_angles123(a)) - a).norm(), 1e-12) << a.transpose();
  }
}

TEST(Rotation, AngleRatesMatchFiniteDifferences) {
  // Integrate Ḋ = −[ω×]D for a short time and compare the change of the angles.
  const Vector3 a(0.2, -0.3, 0.9);
  const Vector3 w(0.5, -0.7, 1.2);
  const double h = 1e-6;
  const Matrix3 d = dcm_from_angles123(a);
  const Matrix3 d_next = reorthonormalize(d - h * skew(w) * d);
  const Vector3 numeric = (angles123_from_dcm(d_next) - a) / h;
  EXPECT_LT((numeric - angle123_rates(a, w)).norm(), 1e-5);
}

TEST(Rotation, WrapsToHalfOpenInterval) {
  constexpr double kPi = 3.14159265358979323846;
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_NEAR(wrap_angle(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(wrap_angle(0.25 + 8 * kPi), 0.25, 1e-12);
}

TEST(Plant, AttitudeStaysOrthonormalOverAHundredThousandSteps) {
  VehicleParams v;
  const MultirotorPlant plant(v);
  PlantState s = plant.hover_state(Vector3::Zero(), 0.0);
  s.w_b = Vector3(1.3, -2.1, 3.7);  // tumbling, torque-free apart from the rotors' balance
  RotorCommand cmd;
  cmd.speed.fill(v.hover_rotor_speed());
  const NoDisturbance none;
  for (int k = 0; k < 100000; ++k) plant.step(k * 0.01, 0.01, cmd, none, s);
  EXPECT_LT((s.D_bg.transpose() * s.D_bg - Matrix3::Identity()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(s.D_bg.determinant(), 1.0, 1e-9);
}

}  // namespace
}  // namespace wayguide
