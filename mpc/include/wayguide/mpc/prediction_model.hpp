#pragma once
/// @file
/// The MPC's prediction model: the reduced closed-loop model (eqs 6–7, SPEC §3) discretised
/// exactly with a zero-order hold on the command.
///
/// Per channel c ∈ {x, y, z, ψ}: `q̈ = −k q − c q̇ + k (u + d)` with `k` = stiffness, `c` =
/// damping. The state of one channel is (q, q̇); the MPC stacks the four channels as
/// `x = (q_x, q_y, q_z, ψ, q̇_x, q̇_y, q̇_z, ψ̇)` and the input as `u = (r̄1, r̄2, r̄3, ψ̄)`.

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

/// The four channels of eqs (6)–(7) under a zero-order hold of `step` seconds.
struct DiscreteReducedModel {
  double step = 0.0;                       ///< h, s
  std::array<DiscreteChannel, 4> channel;  ///< x, y, z, heading

  /// A = exp(A_c h), B = ∫₀ʰ exp(A_c s) ds B_c, from the exponential of the augmented matrix.
  /// Throws std::invalid_argument for bad gains or a step that is not > 0.
  static DiscreteReducedModel zero_order_hold(const ReducedModelGains& gains, double step);

  /// x_{k+1} for input `u` (commands) plus input-referred disturbance `d`, both held over h.
  State8 propagate(const State8& x, const Eigen::Vector4d& u,
                   const Eigen::Vector4d& d = Eigen::Vector4d::Zero()) const;
};

/// The continuous right-hand side of eqs (6)–(7) for the stacked state, for tests and checks.
State8 reduced_model_derivative(const ReducedModelGains& gains, const State8& x,
                                const Eigen::Vector4d& u, const Eigen::Vector4d& d);

}  // namespace wayguide::mpc
