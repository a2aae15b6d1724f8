#include "wayguide/mpc/prediction_model.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace wayguide::mpc {

DiscreteReducedModel DiscreteReducedModel::zero_order_hold(const ReducedModelGains& gains,
                                                           double step) {
  gains.validate();
  if (!(std::isfinite(step) && step > 0.0)) {
    std::ostringstream msg;
    msg << "mpc.step must be > 0, got " << step;
    throw std::invalid_argument(msg.str());
  }
  DiscreteReducedModel model;
  model.step = step;
  for (int c = 0; c < 4; ++c) {
    const double k = gains.stiffness[c];
    const double d = gains.damping[c];
    // exp([[A, B], [0, 0]] h) = [[Φ, Γ], [0, 1]]: the exact ZOH pair in one exponential.
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    m(0, 1) = 1.0;
    m(1, 0) = -k;
    m(1, 1) = -d;
    m(1, 2) = k;
    const Eigen::Matrix3d e = (m * step).exp();
    model.channel[c].A = e.topLeftCorner<2, 2>();
    model.channel[c].B = e.topRightCorner<2, 1>();
  }
  return model;
}

DiscreteReducedModel DiscreteReducedModel::zero_order_hold_with_lag(const ReducedModelGains& gains,
                                                                    double step,
                                                                    double lag_time_constant) {
  DiscreteReducedModel model = zero_order_hold(gains, step);
  if (!(std::isfinite(lag_time_constant) && lag_time_constant > 0.0)) {
    std::ostringstream msg;
    msg << "mpc.attitude_time_constant must be > 0, got " << lag_time_constant;
    throw std::invalid_argument(msg.str());
  }
  model.lag_time_constant = lag_time_constant;
  for (int c = 0; c < 2; ++c) {
    const double k = gains.stiffness[c];
    const double d = gains.damping[c];
    const double tau = lag_time_constant;
    Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
    m(0, 1) = 1.0;
    m(1, 2) = 1.0;
    m(2, 0) = -k / tau;
    m(2, 1) = -d / tau;
    m(2, 2) = -1.0 / tau;
    m(2, 3) = k / tau;
    const Eigen::Matrix4d e = (m * step).exp();
    model.lag_channel[c].A = e.topLeftCorner<3, 3>();
    model.lag_channel[c].B = e.topRightCorner<3, 1>();
  }
  return model;
}

Eigen::VectorXd DiscreteReducedModel::propagate_full(const Eigen::VectorXd& x,
                                                     const Eigen::Vector4d& u,
                                                     const Eigen::Vector4d& d) const {
  if (x.size() != state_size())
    throw std::invalid_argument("DiscreteReducedModel::propagate_full: wrong state size");
  if (!has_lag()) return propagate(State8(x), u, d);
  Eigen::VectorXd next = x;
  for (int c = 0; c < 4; ++c) {
    if (c < 2) {
      const Eigen::Vector3d xc(x[c], x[4 + c], x[8 + c]);
      const Eigen::Vector3d n = lag_channel[c].A * xc + lag_channel[c].B * (u[c] + d[c]);
      next[c] = n[0];
      next[4 + c] = n[1];
      next[8 + c] = n[2];
    } else {
      const Eigen::Vector2d xc(x[c], x[4 + c]);
      const Eigen::Vector2d n = channel[c].A * xc + channel[c].B * (u[c] + d[c]);
      next[c] = n[0];
      next[4 + c] = n[1];
    }
  }
  return next;
}

State8 DiscreteReducedModel::propagate(const State8& x, const Eigen::Vector4d& u,
                                       const Eigen::Vector4d& d) const {
  if (has_lag())
    throw std::logic_error(
        "DiscreteReducedModel::propagate: the model has the lag; use "
        "propagate_full");
  State8 next;
  for (int c = 0; c < 4; ++c) {
    const Eigen::Vector2d xc(x[c], x[4 + c]);
    const Eigen::Vector2d n = channel[c].A * xc + channel[c].B * (u[c] + d[c]);
    next[c] = n[0];
    next[4 + c] = n[1];
  }
  return next;
}

State8 reduced_model_derivative(const ReducedModelGains& gains, const State8& x,
                                const Eigen::Vector4d& u, const Eigen::Vector4d& d) {
  State8 dx;
  for (int c = 0; c < 4; ++c) {
    dx[c] = x[4 + c];
    dx[4 + c] = reduced_channel_acceleration(gains.stiffness[c], gains.damping[c], x[c], x[4 + c],
                                             u[c] + d[c]);
  }
  return dx;
}

Eigen::VectorXd lagged_model_derivative(const ReducedModelGains& gains, double lag_time_constant,
                                        const Eigen::VectorXd& x, const Eigen::Vector4d& u,
                                        const Eigen::Vector4d& d) {
  Eigen::VectorXd dx = Eigen::VectorXd::Zero(10);
  const State8 head = x.head<8>();
  dx.head<8>() = reduced_model_derivative(gains, head, u, d);
  for (int c = 0; c < 2; ++c) {
    dx[4 + c] = x[8 + c];
    dx[8 + c] =
        (gains.stiffness[c] * (u[c] + d[c] - x[c]) - gains.damping[c] * x[4 + c] - x[8 + c]) /
        lag_time_constant;
  }
  return dx;
}

}  // namespace wayguide::mpc
