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

State8 DiscreteReducedModel::propagate(const State8& x, const Eigen::Vector4d& u,
                                       const Eigen::Vector4d& d) const {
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

}  // namespace wayguide::mpc
