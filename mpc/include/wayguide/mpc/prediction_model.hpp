#pragma once
/// @file
/// The MPC's prediction model: the reduced closed-loop model (eqs 6–7, docs/model.md §3) discretised
/// exactly with a zero-order hold on the command.
///
/// Per channel c ∈ {x, y, z, ψ}: `q̈ = −k q − c q̇ + k (u + d)` with `k` = stiffness, `c` =
/// damping. The state of one channel is (q, q̇); the MPC stacks the four channels as
/// `x = (q_x, q_y, q_z, ψ, q̇_x, q̇_y, q̇_z, ψ̇)` and the input as `u = (r̄1, r̄2, r̄3, ψ̄)`.
///
/// Optionally (`zero_order_hold_with_lag`) the horizontal channels carry the attitude loop's
/// lag: their acceleration `a` follows the commanded one with a first-order response,
/// `ȧ = (k (u + d − q) − c q̇ − a) / τ`, `q̈ = a`, and the state grows to
/// `x = (q, q̇, a_x, a_y) ∈ R¹⁰`. The vertical channel (thrust) and the heading have no lag.

#include <Eigen/Core>
#include <array>

#include "wayguide/guidance/reduced_model.hpp"

namespace wayguide::mpc {

using State8 = Eigen::Matrix<double, 8, 1>;

/// One channel sampled at step h: `(q, q̇)_{k+1} = A (q, q̇)_k + B (u_k + d)`.
struct DiscreteChannel {
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity();
  Eigen::Vector2d B = Eigen::Vector2d::Zero();
};

/// A horizontal channel with the attitude lag: `(q, q̇, a)_{k+1} = A (q, q̇, a)_k + B (u_k + d)`.
struct DiscreteLagChannel {
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  Eigen::Vector3d B = Eigen::Vector3d::Zero();
};

/// The four channels of eqs (6)–(7) under a zero-order hold of `step` seconds.
struct DiscreteReducedModel {
  double step = 0.0;                              ///< h, s
  std::array<DiscreteChannel, 4> channel;         ///< x, y, z, heading (without the lag)
  double lag_time_constant = 0.0;                 ///< τ of the attitude lag, s; 0: no lag
  std::array<DiscreteLagChannel, 2> lag_channel;  ///< x, y with the lag (used when τ > 0)

  bool has_lag() const { return lag_time_constant > 0.0; }
  /// 8, or 10 with the lag (the horizontal accelerations a_x, a_y last).
  int state_size() const { return has_lag() ? 10 : 8; }

  /// A = exp(A_c h), B = ∫₀ʰ exp(A_c s) ds B_c, from the exponential of the augmented matrix.
  /// Throws std::invalid_argument for bad gains or a step that is not > 0.
  static DiscreteReducedModel zero_order_hold(const ReducedModelGains& gains, double step);
  /// The same with the attitude lag of time constant `lag_time_constant` (> 0, s) on the x and
  /// y channels. Throws std::invalid_argument for a time constant that is not > 0.
  static DiscreteReducedModel zero_order_hold_with_lag(const ReducedModelGains& gains, double step,
                                                       double lag_time_constant);

  /// x_{k+1} for input `u` (commands) plus input-referred disturbance `d`, both held over h.
  /// The model without the lag only (throws std::logic_error otherwise).
  State8 propagate(const State8& x, const Eigen::Vector4d& u,
                   const Eigen::Vector4d& d = Eigen::Vector4d::Zero()) const;
  /// x_{k+1} for a state of `state_size()` entries, with or without the lag.
  Eigen::VectorXd propagate_full(const Eigen::VectorXd& x, const Eigen::Vector4d& u,
                                 const Eigen::Vector4d& d = Eigen::Vector4d::Zero()) const;
};

/// The continuous right-hand side of eqs (6)–(7) for the stacked state, for tests and checks.
State8 reduced_model_derivative(const ReducedModelGains& gains, const State8& x,
                                const Eigen::Vector4d& u, const Eigen::Vector4d& d);
/// The continuous right-hand side of the model with the attitude lag (10 states), for tests.
Eigen::VectorXd lagged_model_derivative(const ReducedModelGains& gains, double lag_time_constant,
                                        const Eigen::VectorXd& x, const Eigen::Vector4d& u,
                                        const Eigen::Vector4d& d);

}  // namespace wayguide::mpc
