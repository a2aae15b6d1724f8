#pragma once
/// @file
/// The disturbance observer of the offset-free MPC (`mpc-do`): per channel, a steady-state
/// Kalman filter on the reduced model (eqs 6–7) augmented with a constant input disturbance,
///   (q, q̇, d)_{k+1} = Φ (q, q̇, d)_k + Γ u_k,   ḋ = w,
/// with the measured (q, q̇) as output. d̂ is input-referred (the γ, β of eqs 6–7): m for the
/// position channels, rad for heading. The MPC adds it to its commands in the prediction, which
/// is what makes the closed loop offset-free (Pannocchia & Rawlings 2003).

#include <Eigen/Core>
#include <array>

#include "wayguide/guidance/reduced_model.hpp"
#include "wayguide/mpc/mpc_params.hpp"

namespace wayguide::mpc {

class InputDisturbanceObserver {
 public:
  /// `step`: the interval between updates, s. Throws std::invalid_argument for bad parameters.
  InputDisturbanceObserver(const ReducedModelGains& gains, const ObserverParams& params,
                           double step);

  /// Starts at the measured (q, q̇) with d̂ = 0.
  void reset(const Eigen::Vector4d& q, const Eigen::Vector4d& q_dot);

  /// One predict–correct step: `command` is what was held over the last step, (q, q̇) what is
  /// measured now.
  void update(const Eigen::Vector4d& command, const Eigen::Vector4d& q,
              const Eigen::Vector4d& q_dot);

  const Eigen::Vector4d& disturbance() const { return d_; }
  /// The steady-state gain of channel c (3×2: rows q, q̇, d; columns q, q̇ innovations).
  const Eigen::Matrix<double, 3, 2>& gain(int c) const { return channel_[c].L; }

 private:
  struct Channel {
    Eigen::Matrix3d Phi;
    Eigen::Vector3d Gamma;
    Eigen::Matrix<double, 3, 2> L;
    Eigen::Vector3d xi = Eigen::Vector3d::Zero();
  };
  std::array<Channel, 4> channel_;
  Eigen::Vector4d d_ = Eigen::Vector4d::Zero();
};

}  // namespace wayguide::mpc
