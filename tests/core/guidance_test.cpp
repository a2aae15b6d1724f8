#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "reduced_model_harness.hpp"
#include "wayguide/guidance/agsmc.hpp"
#include "wayguide/guidance/reference_filter.hpp"

namespace wayguide {
namespace {

using testing::ReducedState;

TEST(ReferenceFilter, MatchesItsAnalyticStepResponse) {
  const double p = 1.3;
  ReferenceFilter f(ReferenceFilterParams{p});
  f.reset(Eigen::Vector4d::Zero());
  const Eigen::Vector4d w(1.0, -2.0, 0.5, 3.0);
  const double dt = 0.01;
  for (int k = 1; k <= 800; ++k) {
    f.step(w, dt);
    const double t = k * dt, pt = p * t, e = std::exp(-pt);
    const double y = 1.0 - e * (1.0 + pt + 0.5 * pt * pt);  // triple pole at −p
    const double y_dot = 0.5 * p * pt * pt * e;
    const double y_ddot = 0.5 * p * p * e * (2.0 * pt - pt * pt);
    for (int i = 0; i < 4; ++i) {
      ASSERT_NEAR(f.sample().eta[i], w[i] * y, 1e-12) << "t = " << t;
      ASSERT_NEAR(f.sample().eta_dot[i], w[i] * y_dot, 1e-12);
      ASSERT_NEAR(f.sample().eta_ddot[i], w[i] * y_ddot, 1e-11);
    }
  }
}

TEST(ReferenceFilter, ReachesStepWithoutOvershoot) {
  ReferenceFilter f;
  f.reset(Eigen::Vector4d::Zero());
  double max_eta = 0.0;
  for (int k = 0; k < 3000; ++k) {
    f.step(Eigen::Vector4d::Ones(), 0.01);
    max_eta = std::max(max_eta, f.sample().eta[0]);
  }
  EXPECT_LE(max_eta, 1.0 + 1e-12);
  EXPECT_NEAR(f.sample().eta[0], 1.0, 1e-9);
}

// Flies the AGSMC on the reduced model it is designed on, with disturbance d(t).
struct ReducedFlight {
  explicit ReducedFlight(AgsmcParams params, double h = 0.01) : h(h), guidance(params, model) {}

  template <typename Disturbance, typename Check>
  void run(double duration, const Eigen::Vector4d& target, Disturbance d, Check check) {
    ReferenceFilter ref;
    ref.reset(Eigen::Vector4d::Zero());
    ReducedState s;
    const auto steps = static_cast<int>(std::lround(duration / h));
    for (int k = 0; k < steps; ++k) {
      const double t = k * h;
      GuidanceInput in = testing::reduced_input(t, s, ref.sample());
      if (k == 0) guidance.reset(in);
      const GuidanceCommand cmd = guidance.update(in);
      const Eigen::Vector4d u(cmd.position_g.x(), cmd.position_g.y(), cmd.position_g.z(),
                              cmd.heading);
      check(t, guidance, u, d(t));
      s = testing::reduced_step(model, s, u, d, t, h);
      ref.step(target, h);
    }
  }

  ReducedModelGains model;
  double h;
  AgsmcGuidance guidance;
};

Eigen::Vector4d paper_like_disturbance(double t) {
  // Input-referred: γ = f_d/(m K3) and β = τ_d/(K1,33 J33) for the paper's amplitudes.
  return Eigen::Vector4d(0.2 / 3.0 * std::sin(t), 0.2 / 3.0 * std::sin(t), 0.2 / 3.0 * std::sin(t),
                         0.01 / (3.0 * 0.03) * std::sin(2.0 * t));
}

TEST(AgsmcGuidance, SlidingVariableStartsAtZero) {
  AgsmcGuidance g(AgsmcParams{}, ReducedModelGains{});
  ReducedState s;
  s.q << 0.3, -0.2, 0.1, 0.4;  // start off the reference: σ(0) ≠ 0
  s.q_dot << 0.1, 0.2, -0.3, 0.05;
  ReferenceFilter ref;
  ref.reset(Eigen::Vector4d::Zero());
  const GuidanceInput in = testing::reduced_input(0.0, s, ref.sample());
  g.reset(in);
  g.update(in);
  EXPECT_LT(g.sliding_variables().norm(), 1e-15);
}

TEST(AgsmcGuidance, StaysInItsBoundaryLayerWithoutDisturbance) {
  AgsmcParams p;
  p.kappa0 = Eigen::Vector3d(0.5, 0.5, 0.5);
  ReducedFlight flight(p, 0.001);
  double worst1 = 0.0, worst2 = 0.0, worst3 = 0.0;
  flight.run(
      10.0, Eigen::Vector4d(1.0, -1.0, 1.0, 0.5), [](double) { return Eigen::Vector4d::Zero(); },
      [&](double, const AgsmcGuidance& g, const Eigen::Vector4d&, const Eigen::Vector4d&) {
        const Eigen::Vector4d s = g.sliding_variables();
        worst1 = std::max({worst1, std::abs(s[0]), std::abs(s[1])});
        worst2 = std::max(worst2, std::abs(s[2]));
        worst3 = std::max(worst3, std::abs(s[3]));
      });
  EXPECT_LE(worst1, p.epsilon[0]);
  // The switching channels chatter within a band of the order of κ h around s = 0.
  EXPECT_LE(worst2, p.epsilon[1]);
  EXPECT_LE(worst3, p.epsilon[2]);
  // No adaptation was needed: κ stayed at κ(0).
  EXPECT_EQ(flight.guidance.switching_gain(), p.kappa0);
}

TEST(AgsmcGuidance, SwitchingGainNeverDecreases) {
  ReducedFlight flight(AgsmcParams{});
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  bool grew = false;
  flight.run(20.0, Eigen::Vector4d(1.0, 1.0, 1.0, 0.5), paper_like_disturbance,
             [&](double, const AgsmcGuidance& g, const Eigen::Vector4d&, const Eigen::Vector4d&) {
               const Eigen::Vector3d k = g.switching_gain();
               for (int i = 0; i < 3; ++i) ASSERT_GE(k[i], previous[i]);
               grew = grew || (k - previous).maxCoeff() > 0.0;
               previous = k;
             });
  EXPECT_TRUE(grew);
  EXPECT_GT(previous.minCoeff(), 0.0);
}

TEST(AgsmcGuidance, SlidingDynamicsMatchTheDesign) {
  // ṡ = −κ sat(s) + B d, checked by finite differences of s along a fine-step flight.
  AgsmcParams p;
  p.kappa0 = Eigen::Vector3d(0.3, 0.3, 0.3);
  p.gamma.setZero();  // hold κ so that ṡ has no jump from adaptation
  const double h = 1e-4;
  ReducedFlight flight(p, h);
  bool have_prev = false;
  Eigen::Vector4d s_prev, predicted_prev;
  double worst = 0.0;
  int checked = 0;
  flight.run(3.0, Eigen::Vector4d(1.0, 0.5, 1.0, 0.5), paper_like_disturbance,
             [&](double, const AgsmcGuidance& g, const Eigen::Vector4d&, const Eigen::Vector4d& d) {
               const Eigen::Vector4d s = g.sliding_variables();
               const Eigen::Vector3d k = g.switching_gain();
               const auto sat = [&](double x) {
                 return std::abs(x) <= p.epsilon[0] ? x / p.epsilon[0] : (x > 0 ? 1.0 : -1.0);
               };
               const auto sgn = [](double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); };
               const ReducedModelGains m;
               Eigen::Vector4d predicted;
               predicted << -k[0] * sat(s[0]) + m.stiffness[0] * d[0],
                   -k[0] * sat(s[1]) + m.stiffness[1] * d[1],
                   -k[1] * sgn(s[2]) + m.stiffness[2] * d[2],
                   -k[2] * sgn(s[3]) + m.stiffness[3] * d[3];
               if (have_prev) {
                 const Eigen::Vector4d numeric = (s - s_prev) / h;
                 // The x–y channel is continuous; compare it at every step.
                 worst = std::max(
                     worst, (numeric.head<2>() - predicted_prev.head<2>()).cwiseAbs().maxCoeff());
                 ++checked;
               }
               s_prev = s;
               predicted_prev = predicted;
               have_prev = true;
             });
  EXPECT_GT(checked, 1000);
  EXPECT_LT(worst, 2e-3);
}

// A disturbance that acts for the first 10 s only: the gain it raised is no longer needed.
Eigen::Vector4d disturbance_then_calm(double t) {
  return t < 10.0 ? paper_like_disturbance(t) : Eigen::Vector4d::Zero();
}

Eigen::Vector3d gains_after(AgsmcParams p, double duration, Eigen::Vector3d* peak = nullptr) {
  ReducedFlight flight(p);
  Eigen::Vector3d top = Eigen::Vector3d::Zero();
  flight.run(duration, Eigen::Vector4d(1.0, 1.0, 1.0, 0.5), disturbance_then_calm,
             [&](double, const AgsmcGuidance& g, const Eigen::Vector4d&, const Eigen::Vector4d&) {
               top = top.cwiseMax(g.switching_gain());
             });
  if (peak) *peak = top;
  return flight.guidance.switching_gain();
}

TEST(AgsmcGuidance, IncreaseDecreaseLowersTheGainOnceTheDisturbanceStops) {
  AgsmcParams p;
  p.adaptation = Adaptation::IncreaseDecrease;
  p.kappa_min = Eigen::Vector3d(0.01, 0.01, 0.01);
  Eigen::Vector3d peak;
  const Eigen::Vector3d end = gains_after(p, 60.0, &peak);
  // Inside the layer it falls at γ‖s‖ < γε, slowly: a third of the peak in the 50 s of calm.
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(peak[i], 0.05) << i;
    EXPECT_LT(end[i], 0.9 * peak[i]) << i;   // it came down
    EXPECT_GE(end[i], p.kappa_min[i]) << i;  // not below its floor
  }
  // The paper's law keeps what it reached.
  Eigen::Vector3d monotonic_peak;
  const Eigen::Vector3d monotonic = gains_after(AgsmcParams{}, 60.0, &monotonic_peak);
  EXPECT_EQ(monotonic, monotonic_peak);
}

TEST(AgsmcGuidance, LeakageRelaxesTheGainTowardsKappaMin) {
  AgsmcParams p;
  p.adaptation = Adaptation::Leakage;
  p.leakage = Eigen::Vector3d(0.2, 0.2, 0.2);
  p.kappa_min = Eigen::Vector3d(0.02, 0.02, 0.02);
  Eigen::Vector3d peak;
  const Eigen::Vector3d end = gains_after(p, 60.0, &peak);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(peak[i], end[i]) << i;
    // 50 s of calm at ℓ = 0.2: κ − κ_min falls by e^{−10} or more, less what the layer's edge adds.
    EXPECT_NEAR(end[i], p.kappa_min[i], 0.02) << i;
  }
}

TEST(AgsmcGuidance, NoAdaptationPassesItsCeiling) {
  for (const Adaptation a :
       {Adaptation::Monotonic, Adaptation::IncreaseDecrease, Adaptation::Leakage}) {
    AgsmcParams p;
    p.adaptation = a;
    p.gamma = Eigen::Vector3d(20.0, 20.0, 20.0);  // fast, so that the ceiling is met
    p.kappa_max = Eigen::Vector3d(0.05, 0.04, 0.03);
    Eigen::Vector3d peak;
    (void)gains_after(p, 12.0, &peak);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(peak[i], p.kappa_max[i]) << i;
  }
}

TEST(AgsmcGuidance, Kappa1CeilingIsAFractionOfTheStabilityLimit) {
  AgsmcParams p;
  p.kappa1_ceiling = 0.5;
  // Built without a limit, the ceiling has nothing to be a fraction of.
  EXPECT_THROW(AgsmcGuidance(p, ReducedModelGains{}), std::invalid_argument);
  // With one, κ1 is held at 0.5 × 0.8 however fast it adapts.
  p.gamma = Eigen::Vector3d(50.0, 0.0, 0.0);
  AgsmcGuidance g(p, ReducedModelGains{}, "agsmc", 0.8);
  testing::ReducedState s;
  ReferenceFilter ref;
  ref.reset(Eigen::Vector4d::Zero());
  for (int k = 0; k < 100; ++k) {
    s.q_dot.x() = 1.0;  // far outside the layer
    const GuidanceInput in = testing::reduced_input(0.01 * k, s, ref.sample());
    if (k == 0) g.reset(in);
    (void)g.update(in);
  }
  EXPECT_DOUBLE_EQ(g.switching_gain()[0], 0.4);
  // κ(0) past the ceiling is refused, naming both.
  p.kappa0[0] = 0.5;
  try {
    AgsmcGuidance(p, ReducedModelGains{}, "agsmc", 0.8);
    ADD_FAILURE() << "kappa0 above the ceiling was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ceiling 0.4"), std::string::npos) << e.what();
  }
}

TEST(AgsmcGuidance, NamesTheGainThatPassedItsLimit) {
  // κ1 driven up fast against a low limit: the mechanism names it, its value and the time.
  AgsmcParams p;
  p.gamma = Eigen::Vector3d(5.0, 1.0, 1.0);
  AgsmcGuidance g(p, ReducedModelGains{}, "agsmc", 0.05);
  testing::ReducedState s;
  s.q << 0.3, 0.0, 0.0, 0.0;
  ReferenceFilter ref;
  ref.reset(Eigen::Vector4d::Zero());
  EXPECT_EQ(g.loss_mechanism(), "");
  for (int k = 0; k < 200; ++k) {
    const GuidanceInput in = testing::reduced_input(0.01 * k, s, ref.sample());
    if (k == 0) g.reset(in);
    (void)g.update(in);
    s.q_dot.x() = 0.5;  // an error that keeps s1 outside its layer
  }
  const std::string m = g.loss_mechanism();
  EXPECT_NE(m.find("kappa1 passed the 0.05 m/s^2"), std::string::npos) << m;
  EXPECT_NE(m.find("monotonic never lowers it"), std::string::npos) << m;
  // reset() forgets it.
  g.reset(testing::reduced_input(0.0, testing::ReducedState{}, ref.sample()));
  EXPECT_EQ(g.loss_mechanism(), "");
}

TEST(AgsmcGuidance, RejectsNonPositiveBoundaryLayer) {
  AgsmcParams p;
  p.epsilon[1] = 0.0;
  EXPECT_THROW(AgsmcGuidance(p, ReducedModelGains{}), std::invalid_argument);
  ReducedModelGains m;
  m.stiffness[2] = -1.0;
  EXPECT_THROW(AgsmcGuidance(AgsmcParams{}, m), std::invalid_argument);
}

TEST(UnsupervisedGuidance, CommandsTheReference) {
  UnsupervisedGuidance g;
  GuidanceInput in;
  in.reference.eta << 1.0, 2.0, 3.0, 0.5;
  const GuidanceCommand cmd = g.update(in);
  EXPECT_EQ(cmd.position_g, Vector3(1.0, 2.0, 3.0));
  EXPECT_EQ(cmd.heading, 0.5);
}

}  // namespace
}  // namespace wayguide
