#include <gtest/gtest.h>

#include "wayguide/vehicle/mixer.hpp"
#include "wayguide/vehicle/plant.hpp"

namespace wayguide {
namespace {

TEST(Plant, HoversAtTrimThrustForTenSeconds) {
  const VehicleParams v;
  const MultirotorPlant plant(v);
  PlantState s = plant.hover_state(Vector3(0.0, 0.0, 1.0), 0.4);
  RotorCommand cmd;
  cmd.speed.fill(v.hover_rotor_speed());
  const NoDisturbance none;
  for (int k = 0; k < 1000; ++k) plant.step(k * 0.01, 0.01, cmd, none, s);
  EXPECT_LT((s.r_g - Vector3(0.0, 0.0, 1.0)).norm(), 1e-9);
  EXPECT_LT(s.v_g.norm(), 1e-9);
  EXPECT_LT(s.w_b.norm(), 1e-9);
}

TEST(Plant, FallsFreelyWithRotorsOff) {
  VehicleParams v;
  const MultirotorPlant plant(v);
  PlantState s = plant.hover_state(Vector3::Zero(), 0.0);
  s.rotor_speed.fill(0.0);
  const RotorCommand off{};  // zero spin commands
  const NoDisturbance none;
  const int steps = 200;
  for (int k = 0; k < steps; ++k) plant.step(k * 0.01, 0.01, off, none, s);
  const double t = steps * 0.01;
  EXPECT_NEAR(s.r_g.z(), -0.5 * v.gravity * t * t, 1e-9);
  EXPECT_NEAR(s.v_g.z(), -v.gravity * t, 1e-9);
}

TEST(Plant, TorqueFreeBodyKeepsItsAngularMomentum) {
  VehicleParams v;
  v.inertia_diagonal = Vector3(0.015, 0.02, 0.03);  // asymmetric, so ω itself precesses
  const MultirotorPlant plant(v);
  PlantState s = plant.hover_state(Vector3::Zero(), 0.0);
  s.rotor_speed.fill(0.0);
  s.w_b = Vector3(0.3, 2.0, -0.5);
  const RotorCommand off{};
  const NoDisturbance none;
  const Vector3 J = v.inertia_diagonal;
  const Vector3 h0 = s.D_bg.transpose() * J.cwiseProduct(s.w_b);  // in ground coordinates
  const double energy0 = s.w_b.dot(J.cwiseProduct(s.w_b));
  for (int k = 0; k < 2000; ++k) plant.step(k * 0.005, 0.005, off, none, s);
  const Vector3 h = s.D_bg.transpose() * J.cwiseProduct(s.w_b);
  EXPECT_LT((h - h0).norm() / h0.norm(), 1e-6);
  EXPECT_NEAR(s.w_b.dot(J.cwiseProduct(s.w_b)), energy0, 1e-6 * energy0);
  EXPECT_GT((s.w_b - Vector3(0.3, 2.0, -0.5)).norm(), 0.1);  // it did move
}

TEST(Plant, RotorsFollowTheirFirstOrderLag) {
  const VehicleParams v;
  const MultirotorPlant plant(v);
  PlantState s = plant.hover_state(Vector3::Zero(), 0.0);
  const double w0 = s.rotor_speed[0];
  RotorCommand cmd;
  cmd.speed.fill(w0 + 10.0);
  const NoDisturbance none;
  plant.step(0.0, 0.01, cmd, none, s);
  // RK4 on a linear ODE is exactly the 4th-order Taylor polynomial of exp(−h/τ); the step
  // is within 5e-3 rad/s of the exact exponential response as well.
  const double x = 0.01 / v.rotor.time_constant;
  const double rk4_decay = 1.0 - x + x * x / 2.0 - x * x * x / 6.0 + x * x * x * x / 24.0;
  EXPECT_NEAR(s.rotor_speed[0], w0 + 10.0 * (1.0 - rk4_decay), 1e-9);
  EXPECT_NEAR(s.rotor_speed[0], w0 + 10.0 * (1.0 - std::exp(-x)), 5e-3);
}

TEST(Mixer, InvertsExactlyInsideItsLimits) {
  const VehicleParams v;
  const Mixer mixer(v);
  const double thrust = 11.0;
  const Vector3 torque(0.05, -0.08, 0.01);
  const RotorCommand cmd = mixer.mix(thrust, torque);
  for (bool sat : cmd.saturated) EXPECT_FALSE(sat);
  const Eigen::Vector4d w = mixer.wrench_from_speeds(cmd.speed);
  EXPECT_NEAR(w[0], thrust, 1e-12);
  EXPECT_LT((w.tail<3>() - torque).norm(), 1e-12);
}

TEST(Mixer, ClampsAndFlagsOutsideItsLimits) {
  const VehicleParams v;
  const Mixer mixer(v);
  const RotorCommand high = mixer.mix(100.0, Vector3::Zero());  // 25 N a rotor > 8.1 N max
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_TRUE(high.saturated[i]);
    EXPECT_DOUBLE_EQ(high.speed[i], v.rotor.max_speed);
  }
  const RotorCommand roll = mixer.mix(2.0, Vector3(1.0, 0.0, 0.0));  // needs negative thrusts
  bool any = false;
  for (std::size_t i = 0; i < 4; ++i) {
    any = any || roll.saturated[i];
    EXPECT_GE(roll.speed[i], v.rotor.min_speed);
    EXPECT_LE(roll.speed[i], v.rotor.max_speed);
  }
  EXPECT_TRUE(any);
}

TEST(VehicleParams, RejectsNonPositiveMassNamingTheField) {
  VehicleParams v;
  v.mass = -2.0;
  try {
    v.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.mass must be > 0, got -2"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace wayguide
