#pragma once
/// @file
/// How large a switching gain the inner loops tolerate (docs/guidance.md, "Where the paper's law
/// breaks"). Inside its boundary layer the x–y switching term κ1 sat(s1/ε1) is a linear gain
/// g = κ1/ε1 on s1, so the outer loop closes σ̇ = −g σ through the attitude loop, which the
/// reduced model (eqs 6–7) takes as instantaneous. Per horizontal axis, linearised about hover,
///
///   ë = H(s) a_c,   a_c = −C1 ė − g (C1 e + ė),
///   H(s) = K1 / ((τ s + 1) s² + K2 s + K1) · e^{−s d},
///
/// with K1, K2 the attitude loop's stiffness and damping of that axis (eq. 4), τ the rotors' time
/// constant and d the delay of the zero-order hold (half the step; a first-order Padé
/// approximant). The characteristic polynomial
///
///   s² ((τ s + 1) s² + K2 s + K1)(1 + s d/2) + K1 ((C1 + g) s + C1 g)(1 − s d/2)
///
/// is Hurwitz for g below a limit g*; past it the loop oscillates near the attitude loop's
/// bandwidth and the adaptive law, which sees the oscillation as a disturbance, raises κ1
/// further. At the paper's defaults g* = 9.42 1/s, i.e. κ1 < 0.763 m/s² at ε1 = 0.081.

#include "wayguide/control/inner_loop.hpp"

namespace wayguide {

/// The horizontal loop's pieces that set the limit, per axis (x, y).
struct LateralLoop {
  Eigen::Vector2d attitude_stiffness{60.0, 60.0};  ///< K1,11, K1,22, 1/s²
  Eigen::Vector2d attitude_damping{15.0, 15.0};    ///< K2,11, K2,22, 1/s
  Eigen::Vector2d C1{1.0, 1.0};                    ///< the sliding surface's slopes, 1/s
  double rotor_time_constant = 0.02;               ///< τ, s (0: no rotor lag)
  double delay = 0.005;                            ///< d, s: half the guidance step

  /// The loop of an inner loop's gains, a rotor time constant and a guidance step.
  static LateralLoop of(const InnerLoopGains& inner, const Eigen::Vector2d& C1,
                        double rotor_time_constant, double step);
};

/// Whether the linearised loop with gain `g` = κ1/ε1 (1/s) on one axis is asymptotically stable.
bool lateral_loop_stable(const LateralLoop& loop, int axis, double g);

/// g*: the largest κ1/ε1 (1/s) for which both axes' linearised loops are stable (bisection to a
/// relative 1e-10). Infinite when no gain destabilises them; throws std::invalid_argument for a
/// non-positive or non-finite gain in `loop`.
double lateral_switching_gain_limit(const LateralLoop& loop);

}  // namespace wayguide
