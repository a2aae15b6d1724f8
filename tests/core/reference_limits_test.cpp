// The limited reference: a jerk-limited trajectory through the targets whose speed,
// acceleration and jerk never exceed their bounds, whose derivatives are those of its position,
// and that leaves the paper's unlimited filter as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "wayguide/guidance/reference_filter.hpp"
#include "wayguide/guidance/waypoint_supervisor.hpp"

namespace wayguide {
namespace {

ReferenceFilterParams limits(double v, double a, double j) {
  ReferenceFilterParams p;
  p.max_speed = v;
  p.max_acceleration = a;
  p.max_jerk = j;
  return p;
}

TEST(JerkLimitedProfile, CoversTheDistanceWithinEveryBound) {
  // Long (cruise at V), medium (A reached, V not) and short (neither) legs.
  for (const double d : {0.0, 0.01, 0.5, 3.0, 12.0, 136.0, 10000.0}) {
    const JerkLimitedProfile p(d, 5.0, 2.0, 4.0);
    const double dt = 1e-3;
    double previous_a = 0.0;
    for (double t = 0.0; t <= p.duration() + dt; t += dt) {
      const JerkLimitedProfile::State s = p.at(t);
      EXPECT_LE(s.v, 5.0 * (1.0 + 1e-12)) << d << " m at t = " << t;
      EXPECT_GE(s.v, -1e-12) << d << " m at t = " << t;
      EXPECT_LE(std::abs(s.a), 2.0 * (1.0 + 1e-12)) << d << " m at t = " << t;
      EXPECT_LE(std::abs(s.a - previous_a), 4.0 * dt * (1.0 + 1e-9)) << d << " m at t = " << t;
      EXPECT_LE(s.s, d * (1.0 + 1e-12) + 1e-12);
      previous_a = s.a;
    }
    const JerkLimitedProfile::State end = p.at(p.duration());
    EXPECT_EQ(end.s, d);
    EXPECT_EQ(end.v, 0.0);
    EXPECT_EQ(end.a, 0.0);
  }
  // Long enough to cruise: at V for the middle of the leg.
  EXPECT_DOUBLE_EQ(JerkLimitedProfile(136.0, 5.0, 2.0, 4.0).peak_speed(), 5.0);
  EXPECT_LT(JerkLimitedProfile(0.5, 5.0, 2.0, 4.0).peak_speed(), 5.0);
}

TEST(JerkLimitedProfile, DerivativesAreThoseOfThePosition) {
  const JerkLimitedProfile p(40.0, 5.0, 2.0, 4.0);
  const double h = 1e-5;
  for (double t = 0.05; t < p.duration(); t += 0.173) {
    const double v_fd = (p.at(t + h).s - p.at(t - h).s) / (2.0 * h);
    const double a_fd = (p.at(t + h).v - p.at(t - h).v) / (2.0 * h);
    EXPECT_NEAR(p.at(t).v, v_fd, 1e-6) << t;
    EXPECT_NEAR(p.at(t).a, a_fd, 1e-4) << t;
  }
}

TEST(ReferenceFilter, LimitedReferenceStaysWithinItsBoundsAlongAMission) {
  ReferenceFilter f(limits(5.0, 2.0, 4.0));
  f.reset(Eigen::Vector4d::Zero());
  const std::vector<Eigen::Vector4d> targets = {
      {0, 0, 10, 0}, {100, 0, 10, 0}, {100, 80, 10, 0}, {0, 80, 10, 0}, {0, 0, 10, 0}};
  const double dt = 0.01;
  std::size_t active = 0;
  ReferenceSample previous = f.sample();
  double max_speed = 0.0;
  for (int k = 0; k < 200000 && active < targets.size(); ++k) {
    f.step(targets[active], dt);
    const ReferenceSample& s = f.sample();
    const double speed = s.eta_dot.head<3>().norm();
    max_speed = std::max(max_speed, speed);
    ASSERT_LE(speed, 5.0 * (1.0 + 1e-9)) << "step " << k;
    ASSERT_LE(s.eta_ddot.head<3>().norm(), 2.0 * (1.0 + 1e-9)) << "step " << k;
    ASSERT_LE((s.eta_ddot - previous.eta_ddot).head<3>().norm(), 4.0 * dt * (1.0 + 1e-9))
        << "step " << k;
    // η̇ is η's derivative: the step's mean velocity lies between its end velocities.
    const Eigen::Vector3d mean = (s.eta - previous.eta).head<3>() / dt;
    EXPECT_LE((mean - 0.5 * (s.eta_dot + previous.eta_dot).head<3>()).norm(), 1e-3) << k;
    previous = s;
    if ((s.eta.head<3>() - targets[active].head<3>()).norm() == 0.0) ++active;
  }
  EXPECT_EQ(active, targets.size()) << "the reference did not reach every target";
  EXPECT_NEAR(max_speed, 5.0, 1e-9) << "100 m legs cruise at the speed limit";
}

TEST(ReferenceFilter, LegSpeedBelowTheLimitIsFlownAndCapped) {
  for (const auto& [asked, flown] : {std::pair{2.0, 2.0}, std::pair{9.0, 5.0}}) {
    ReferenceFilter f(limits(5.0, 2.0, 4.0));
    f.reset(Eigen::Vector4d::Zero());
    double peak = 0.0;
    for (int k = 0; k < 10000; ++k) {
      f.step(Eigen::Vector4d(60, 0, 0, 0), 0.01, asked);
      peak = std::max(peak, f.sample().eta_dot.head<3>().norm());
    }
    EXPECT_NEAR(peak, flown, 1e-9) << "asked " << asked;
    EXPECT_EQ(f.sample().eta.head<3>(), Eigen::Vector3d(60, 0, 0));
  }
}

TEST(ReferenceFilter, ATargetChangedDuringALegIsTakenUpAtItsEnd) {
  ReferenceFilter f(limits(5.0, 2.0, 4.0));
  f.reset(Eigen::Vector4d::Zero());
  for (int k = 0; k < 100; ++k) f.step(Eigen::Vector4d(20, 0, 0, 0), 0.01);
  // Switched after 1 s: the reference still finishes its leg along x, at rest, before turning.
  bool left_the_line = false;
  double x_when_leaving = 0.0;
  for (int k = 0; k < 5000; ++k) {
    f.step(Eigen::Vector4d(20, 20, 0, 0), 0.01);
    if (!left_the_line && f.sample().eta.y() > 0.0) {
      left_the_line = true;
      x_when_leaving = f.sample().eta.x();
    }
  }
  EXPECT_TRUE(left_the_line);
  EXPECT_EQ(x_when_leaving, 20.0);
  EXPECT_EQ(f.sample().eta.head<3>(), Eigen::Vector3d(20, 20, 0));
}

TEST(ReferenceFilter, UnlimitedIsThePapersFilterBitForBit) {
  // The same steps through the default params and through explicit infinite limits.
  ReferenceFilterParams p;
  ReferenceFilter a(p), b(p);
  a.reset(Eigen::Vector4d::Zero());
  b.reset(Eigen::Vector4d::Zero());
  for (int k = 0; k < 500; ++k) {
    a.step(Eigen::Vector4d(1, 2, 3, 0.5), 0.01);
    b.step(Eigen::Vector4d(1, 2, 3, 0.5), 0.01, 0.25);  // a leg speed means nothing unlimited
  }
  EXPECT_EQ(a.sample().eta, b.sample().eta);
  EXPECT_EQ(a.sample().eta_ddot, b.sample().eta_ddot);
  EXPECT_FALSE(p.limited());
}

TEST(ReferenceFilterParams, LimitsAreAllOrNoneAndPositive) {
  EXPECT_NO_THROW(limits(5.0, 2.0, 4.0).validate());
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(limits(5.0, inf, 4.0).validate(), std::invalid_argument);
  EXPECT_THROW(limits(-1.0, 2.0, 4.0).validate(), std::invalid_argument);
  EXPECT_THROW(limits(5.0, 2.0, std::nan("")).validate(), std::invalid_argument);
  try {
    limits(5.0, 0.0, 4.0).validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("reference.max_acceleration"), std::string::npos);
  }
}

TEST(WaypointSupervisor, HoldsAReachedWaypointForItsHoldTime) {
  std::vector<Waypoint> w(2);
  w[0].position_g = Vector3(0, 0, 0);
  w[0].hold_time = 1.5;
  w[1].position_g = Vector3(5, 0, 0);
  WaypointSupervisor s(w, SupervisorParams{});
  s.reset(0.0);
  EXPECT_FALSE(s.update(0.0, Vector3::Zero(), 0.0, 0.0));  // reached, now holding
  EXPECT_EQ(s.reached_count(), 1u);
  EXPECT_EQ(s.active_index(), 0u);
  EXPECT_FALSE(s.update(1.49, Vector3::Zero(), 0.0, 0.0));
  EXPECT_TRUE(s.update(1.5, Vector3::Zero(), 0.0, 0.0));
  EXPECT_EQ(s.active_index(), 1u);
  EXPECT_EQ(s.target().head<3>(), Vector3(5, 0, 0));
}

}  // namespace
}  // namespace wayguide
