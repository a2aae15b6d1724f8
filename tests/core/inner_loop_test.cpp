#include <gtest/gtest.h>

#include "reduced_model_harness.hpp"
#include "wayguide/control/inner_loop.hpp"
#include "wayguide/vehicle/plant.hpp"

namespace wayguide {
namespace {

TEST(CascadedInnerLoop, HoldsHoverWithoutCorrection) {
  const VehicleParams v;
  const CascadedInnerLoop loop(v, InnerLoopGains{});
  const MultirotorPlant plant(v);
  const PlantState s = plant.hover_state(Vector3(0.0, 0.0, 1.0), 0.0);
  GuidanceCommand cmd;
  cmd.position_g = Vector3(0.0, 0.0, 1.0);
  const InnerLoopOutput out = loop.compute(s, cmd);
  EXPECT_NEAR(out.thrust, v.mass * v.gravity, 1e-12);
  EXPECT_LT(out.torque_command_b.norm(), 1e-12);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(out.rotors.speed[i], v.hover_rotor_speed(), 1e-9);
}

// The paper's premise (§2.2): with time-scale separation, the full plant under the inner loops
// behaves like the reduced model (6)–(7) for small commands.
TEST(CascadedInnerLoop, FullPlantFollowsTheReducedModelForSmallSteps) {
  const VehicleParams v;
  const InnerLoopGains gains;
  const CascadedInnerLoop loop(v, gains);
  const MultirotorPlant plant(v);
  PlantState s = plant.hover_state(Vector3::Zero(), 0.0);
  ReducedModelGains reduced;
  reduced.stiffness << gains.K3, gains.K1.z();
  reduced.damping << gains.K4, gains.K2.z();
  testing::ReducedState r;
  const NoDisturbance none;
  const double step = 0.1;  // m and rad
  GuidanceCommand cmd;
  cmd.position_g = Vector3(step, -step, step);
  cmd.heading = step;
  const Eigen::Vector4d u(step, -step, step, step);
  double worst_position = 0.0, worst_heading = 0.0;
  const double h = 0.01;
  for (int k = 0; k < 1200; ++k) {
    const double t = k * h;
    plant.step(t, h, loop.compute(s, cmd).rotors, none, s);
    r = testing::reduced_step(
        reduced, r, u, [](double) { return Eigen::Vector4d::Zero(); }, t, h);
    worst_position = std::max(worst_position, (s.r_g - r.q.head<3>()).cwiseAbs().maxCoeff());
    worst_heading = std::max(worst_heading, std::abs(measure_heading(s).heading - r.q[3]));
  }
  // Stated tolerance: 10 % of the step. The attitude loop and the 20 ms rotor lag add a small
  // delay in x–y; z and heading see only the rotor lag.
  EXPECT_LT(worst_position, 0.1 * step);
  EXPECT_LT(worst_heading, 0.1 * step);
  EXPECT_NEAR(s.r_g.x(), step, 1e-3);  // and both settle on the command
}

TEST(InnerLoopGains, RejectsNonPositiveGainNamingIt) {
  InnerLoopGains g;
  g.K3[1] = -2.0;
  try {
    g.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "inner_loop.K3(2,2) must be > 0, got -2");
  }
}

}  // namespace
}  // namespace wayguide
