#pragma once
/// @file
/// The guidance errors of docs/model.md §5, actual minus reference (the paper's `x1 ≜ r̄ − η` is a typo):
/// per channel (x, y, z, heading) the position error `(x1, x3, x5)` and the rate error
/// `(x2, x4, x6)`. Shared by every sliding-mode law.

#include <Eigen/Core>

#include "wayguide/guidance/guidance.hpp"
#include "wayguide/guidance/reduced_model.hpp"

namespace wayguide {

struct TrackingErrors {
  Eigen::Vector4d position = Eigen::Vector4d::Zero();  ///< (x1x, x1y, x3, x5): m, m, m, rad
  Eigen::Vector4d rate = Eigen::Vector4d::Zero();      ///< (x2x, x2y, x4, x6): m/s, rad/s
};

/// `r − η_{1:3}`, `ψ − η4` wrapped to (−π, π] (η4 is unwrapped, ψ measured on the circle), and
/// the corresponding rate errors.
TrackingErrors tracking_errors(const GuidanceInput& input);

/// The drift terms f2, f4, f6 of eqs (9), (11), (13), per channel (x, y, z, heading):
/// `f = −k x_pos − c x_rate − k η − c η̇ − η̈` with the guidance model's stiffness `k` and
/// damping `c` (K3, K4 in position; K1,33, K2,33 in heading).
Eigen::Vector4d reduced_drift(const TrackingErrors& errors, const ReferenceSample& reference,
                              const ReducedModelGains& model);

}  // namespace wayguide
