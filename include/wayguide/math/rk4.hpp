#pragma once
/// @file
/// The classic fourth-order Runge–Kutta step, written once for every integrator in wayguide: the
/// plant (a structured state on SO(3)) and the identifier's channel model (Ceres Jets flow
/// through it). Header-only and templated so that each caller's stages inline.

#include <utility>

namespace wayguide {

/// One RK4 step of size `h` from `x`:
///
///   k1 = f(0, x), k2 = f(1, x + h/2 k1), k3 = f(2, x + h/2 k2), k4 = f(3, x + h k3),
///   x⁺ = x + h/6 (k1 + 2 k2 + 2 k3 + k4),
///
/// with the stage index telling `derivative(stage, state)` where it is evaluated: at t, t + h/2,
/// t + h/2 and t + h (nodes 0, ½, ½, 1). `advance(x, k, a)` returns x + a k and
/// `weighted_sum(k1, k2, k3, k4)` returns k1 + 2 k2 + 2 k3 + k4 (in that order of operations), so
/// that a state with structure (a rotation matrix beside vectors) needs no arithmetic operators.
template <typename State, typename Scalar, typename Derivative, typename Advance,
          typename WeightedSum>
State rk4_step(const State& x, const Scalar& h, Derivative&& derivative, Advance&& advance,
               WeightedSum&& weighted_sum) {
  const Scalar half = 0.5 * h;
  const auto k1 = derivative(0, x);
  const auto k2 = derivative(1, advance(x, k1, half));
  const auto k3 = derivative(2, advance(x, k2, half));
  const auto k4 = derivative(3, advance(x, k3, h));
  return advance(x, weighted_sum(k1, k2, k3, k4), h / 6.0);
}

/// The same for a state with vector arithmetic (Eigen vectors, of doubles or of Jets).
template <typename State, typename Scalar, typename Derivative>
State rk4_step(const State& x, const Scalar& h, Derivative&& derivative) {
  return rk4_step(
      x, h, std::forward<Derivative>(derivative),
      [](const State& s, const State& k, const Scalar& a) -> State { return s + a * k; },
      [](const State& k1, const State& k2, const State& k3, const State& k4) -> State {
        return k1 + 2.0 * k2 + 2.0 * k3 + k4;
      });
}

}  // namespace wayguide
