#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "wayguide/mpc/disturbance_observer.hpp"
#include "wayguide/mpc/prediction_model.hpp"

namespace wayguide::mpc {
namespace {

State8 rk4(const ReducedModelGains& g, State8 x, const Eigen::Vector4d& u, const Eigen::Vector4d& d,
           double duration, int steps) {
  const double h = duration / steps;
  for (int i = 0; i < steps; ++i) {
    const State8 k1 = reduced_model_derivative(g, x, u, d);
    const State8 k2 = reduced_model_derivative(g, x + 0.5 * h * k1, u, d);
    const State8 k3 = reduced_model_derivative(g, x + 0.5 * h * k2, u, d);
    const State8 k4 = reduced_model_derivative(g, x + h * k3, u, d);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

TEST(PredictionModel, ZeroOrderHoldMatchesFineRk4) {
  ReducedModelGains g;
  g.stiffness << 3.0, 2.5, 4.0, 3.0;  // distinct channels catch a mixed-up index
  g.damping << 4.5, 3.0, 5.0, 4.5;
  const double h = 0.05;
  const DiscreteReducedModel m = DiscreteReducedModel::zero_order_hold(g, h);
  State8 x;
  x << 0.3, -0.2, 1.1, 0.5, 0.4, -0.7, 0.1, -0.3;
  const Eigen::Vector4d u(1.0, 0.5, 0.8, 0.2);
  const Eigen::Vector4d d(0.05, -0.1, 0.02, 0.3);
  State8 zoh = x, fine = x;
  for (int k = 0; k < 20; ++k) {  // one second: errors would accumulate
    zoh = m.propagate(zoh, u, d);
    fine = rk4(g, fine, u, d, h, 200);
  }
  EXPECT_LT((zoh - fine).cwiseAbs().maxCoeff(), 1e-11);
}

TEST(PredictionModel, HoldsTheSteadyStateOfItsInput) {
  const DiscreteReducedModel m = DiscreteReducedModel::zero_order_hold(ReducedModelGains{}, 0.05);
  State8 x = State8::Zero();
  x.head<4>() << 1.0, 2.0, 3.0, 0.5;
  const State8 next = m.propagate(x, x.head<4>());
  EXPECT_LT((next - x).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(PredictionModel, ZeroOrderHoldWithTheAttitudeLagMatchesFineRk4) {
  ReducedModelGains g;
  g.stiffness << 3.0, 2.5, 4.0, 3.0;
  g.damping << 4.5, 3.0, 5.0, 4.5;
  const double h = 0.05, tau = 0.25;
  const DiscreteReducedModel m = DiscreteReducedModel::zero_order_hold_with_lag(g, h, tau);
  ASSERT_EQ(m.state_size(), 10);
  Eigen::VectorXd x(10);
  x << 0.3, -0.2, 1.1, 0.5, 0.4, -0.7, 0.1, -0.3, 0.6, -0.4;
  const Eigen::Vector4d u(1.0, 0.5, 0.8, 0.2);
  const Eigen::Vector4d d(0.05, -0.1, 0.02, 0.3);
  Eigen::VectorXd zoh = x, fine = x;
  const int sub = 200;
  const double dt = h / sub;
  for (int k = 0; k < 20; ++k) {
    zoh = m.propagate_full(zoh, u, d);
    for (int i = 0; i < sub; ++i) {
      const Eigen::VectorXd k1 = lagged_model_derivative(g, tau, fine, u, d);
      const Eigen::VectorXd k2 = lagged_model_derivative(g, tau, fine + 0.5 * dt * k1, u, d);
      const Eigen::VectorXd k3 = lagged_model_derivative(g, tau, fine + 0.5 * dt * k2, u, d);
      const Eigen::VectorXd k4 = lagged_model_derivative(g, tau, fine + dt * k3, u, d);
      fine += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }
  EXPECT_LT((zoh - fine).cwiseAbs().maxCoeff(), 1e-10);
  // The vertical and heading channels are those of the model without the lag.
  const DiscreteReducedModel plain = DiscreteReducedModel::zero_order_hold(g, h);
  for (int c = 2; c < 4; ++c) EXPECT_EQ(m.channel[c].A, plain.channel[c].A);
}

TEST(PredictionModel, TheAttitudeLagDelaysTheResponseToAStep) {
  // From rest, a step of the x command: with the lag the vehicle has moved less after 0.1 s,
  // and both settle at the command.
  const ReducedModelGains g;
  const DiscreteReducedModel plain = DiscreteReducedModel::zero_order_hold(g, 0.05);
  const DiscreteReducedModel lagged = DiscreteReducedModel::zero_order_hold_with_lag(g, 0.05, 0.25);
  Eigen::VectorXd a = Eigen::VectorXd::Zero(8), b = Eigen::VectorXd::Zero(10);
  const Eigen::Vector4d u(1.0, 0.0, 0.0, 0.0);
  a = plain.propagate_full(plain.propagate_full(a, u), u);
  b = lagged.propagate_full(lagged.propagate_full(b, u), u);
  EXPECT_GT(a[0], 2.0 * b[0]);
  EXPECT_GT(b[8], 0.0);  // the lagged acceleration has started to rise
  for (int k = 0; k < 400; ++k) {
    a = plain.propagate_full(a, u);
    b = lagged.propagate_full(b, u);
  }
  EXPECT_NEAR(a[0], 1.0, 1e-6);
  EXPECT_NEAR(b[0], 1.0, 1e-6);
  EXPECT_THROW(lagged.propagate(State8::Zero(), u), std::logic_error);
  EXPECT_THROW(DiscreteReducedModel::zero_order_hold_with_lag(g, 0.05, 0.0), std::invalid_argument);
}

TEST(PredictionModel, RejectsNonPositiveStep) {
  EXPECT_THROW(DiscreteReducedModel::zero_order_hold(ReducedModelGains{}, 0.0),
               std::invalid_argument);
}

TEST(InputDisturbanceObserver, ConvergesToConstantInputDisturbance) {
  ReducedModelGains g;
  ObserverParams p;
  InputDisturbanceObserver observer(g, p, 0.01);
  const DiscreteReducedModel m = DiscreteReducedModel::zero_order_hold(g, 0.01);
  State8 x = State8::Zero();
  const Eigen::Vector4d d(0.1, -0.05, 0.02, 0.3);
  observer.reset(x.head<4>(), x.tail<4>());
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector4d u(std::sin(0.02 * k), 0.5, 0.0, -0.2);
    x = m.propagate(x, u, d);
    observer.update(u, x.head<4>(), x.tail<4>());
  }
  EXPECT_LT((observer.disturbance() - d).cwiseAbs().maxCoeff(), 1e-6);
}

}  // namespace
}  // namespace wayguide::mpc
