// The sinusoidal disturbance's phasors (begin_step): the wrench at the RK4 stage times agrees
// with sin() to the rounding of its argument over a 1000 s flight, any other time is evaluated by sin(), and a flight
// after a reset repeats the first bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "wayguide/sim/disturbances.hpp"

namespace wayguide {
namespace {

SinusoidalDisturbance three_frequencies() {
  SinusoidAxes force;
  force.amplitude = Vector3(0.2, 0.3, 0.1);
  force.angular_frequency = Vector3(1.0, 7.3, 1.0);
  force.phase = Vector3(0.0, 0.4, 1.2);
  SinusoidAxes torque;
  torque.amplitude = Vector3::Constant(0.01);
  torque.angular_frequency = Vector3::Constant(2.0);
  return SinusoidalDisturbance(force, torque);
}

TEST(SinusoidPhasors, StageValuesStayWithinRoundingOfSinOverALongFlight) {
  for (const SinusoidalDisturbance& shape : {SinusoidalDisturbance::paper(), three_frequencies()}) {
    SinusoidalDisturbance d = shape;            // advanced by phasors
    const SinusoidalDisturbance exact = shape;  // never told a step: sin() every time
    d.reset(1, 1000.0);
    const PlantState state;
    const double dt = 0.01;
    double worst = 0.0;
    for (int k = 0; k < 100000; ++k) {  // 1000 s
      const double t = static_cast<double>(k) * dt;
      d.begin_step(t, dt);
      for (const double at : {t, t + 0.5 * dt, t + dt}) {
        const Wrench w = d.wrench(at, state);
        const Wrench e = exact.wrench(at, state);
        worst = std::max({worst, (w.force_g - e.force_g).cwiseAbs().maxCoeff(),
                          (w.torque_b - e.torque_b).cwiseAbs().maxCoeff()});
      }
    }
    // Both differ from the true sinusoid by the rounding of ω t (ulp(7300 rad) = 9e-13 at the
    // end) and of the rotations between anchors: 4.9e-13 N measured.
    EXPECT_LT(worst, 2e-12) << "N or N m";
    // A time the step did not prepare is evaluated by sin().
    d.begin_step(5.0, dt);
    EXPECT_EQ(d.wrench(5.003, state).force_g, exact.wrench(5.003, state).force_g);
  }
}

TEST(SinusoidPhasors, AFlightAfterAResetRepeatsTheFirstBitForBit) {
  SinusoidalDisturbance d = three_frequencies();
  const PlantState state;
  std::vector<Wrench> runs[2];
  for (auto& run : runs) {
    d.reset(1, 100.0);
    for (int k = 0; k < 3000; ++k) {
      const double t = static_cast<double>(k) * 0.01;
      d.begin_step(t, 0.01);
      run.push_back(d.wrench(t + 0.005, state));
    }
  }
  for (std::size_t i = 0; i < runs[0].size(); ++i) {
    ASSERT_EQ(runs[0][i].force_g, runs[1][i].force_g) << i;
    ASSERT_EQ(runs[0][i].torque_b, runs[1][i].torque_b) << i;
  }
}

}  // namespace
}  // namespace wayguide
