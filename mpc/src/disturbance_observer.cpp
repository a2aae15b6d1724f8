#include "wayguide/mpc/disturbance_observer.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace wayguide::mpc {

InputDisturbanceObserver::InputDisturbanceObserver(const ReducedModelGains& gains,
                                                   const ObserverParams& params, double step) {
  gains.validate();
  params.validate();
  if (!(std::isfinite(step) && step > 0.0)) {
    std::ostringstream msg;
    msg << "disturbance observer step must be > 0, got " << step;
    throw std::invalid_argument(msg.str());
  }
  for (int c = 0; c < 4; ++c) {
    const double k = gains.stiffness[c];
    const double damping = gains.damping[c];
    Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
    m(0, 1) = 1.0;
    m(1, 0) = -k;
    m(1, 1) = -damping;
    m(1, 2) = k;  // the disturbance enters where the command does
    m(1, 3) = k;
    const Eigen::Matrix4d e = (m * step).exp();
    Channel& ch = channel_[c];
    ch.Phi = e.topLeftCorner<3, 3>();
    ch.Gamma = e.topRightCorner<3, 1>();

    // Discrete noise Q ≈ Q_c h (first order in h, which is ≤ 0.01 s here); R from the sensor σ.
    Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();
    Q(1, 1) = params.model_noise * params.model_noise * step;
    Q(2, 2) = params.disturbance_noise[c] * params.disturbance_noise[c] * step;
    Eigen::Matrix2d R = Eigen::Matrix2d::Zero();
    R(0, 0) = params.position_noise * params.position_noise;
    R(1, 1) = params.velocity_noise * params.velocity_noise;
    Eigen::Matrix<double, 2, 3> H = Eigen::Matrix<double, 2, 3>::Zero();
    H(0, 0) = 1.0;
    H(1, 1) = 1.0;

    // Riccati recursion to its fixed point (a posteriori covariance P).
    Eigen::Matrix3d P = Eigen::Matrix3d::Identity();
    Eigen::Matrix<double, 3, 2> L = Eigen::Matrix<double, 3, 2>::Zero();
    for (int it = 0; it < 100000; ++it) {
      const Eigen::Matrix3d Pm = ch.Phi * P * ch.Phi.transpose() + Q;
      const Eigen::Matrix2d Sinv = (H * Pm * H.transpose() + R).inverse();
      const Eigen::Matrix<double, 3, 2> Ln = Pm * H.transpose() * Sinv;
      const Eigen::Matrix3d Pn = (Eigen::Matrix3d::Identity() - Ln * H) * Pm;
      const double change = (Ln - L).cwiseAbs().maxCoeff();
      L = Ln;
      P = 0.5 * (Pn + Pn.transpose());
      if (it > 10 && change < 1.0e-13) break;
    }
    ch.L = L;
  }
}

void InputDisturbanceObserver::reset(const Eigen::Vector4d& q, const Eigen::Vector4d& q_dot) {
  for (int c = 0; c < 4; ++c) channel_[c].xi = Eigen::Vector3d(q[c], q_dot[c], 0.0);
  d_.setZero();
}

void InputDisturbanceObserver::update(const Eigen::Vector4d& command, const Eigen::Vector4d& q,
                                      const Eigen::Vector4d& q_dot) {
  for (int c = 0; c < 4; ++c) {
    Channel& ch = channel_[c];
    const Eigen::Vector3d predicted = ch.Phi * ch.xi + ch.Gamma * command[c];
    const Eigen::Vector2d innovation(q[c] - predicted[0], q_dot[c] - predicted[1]);
    ch.xi = predicted + ch.L * innovation;
    d_[c] = ch.xi[2];
  }
}

}  // namespace wayguide::mpc
