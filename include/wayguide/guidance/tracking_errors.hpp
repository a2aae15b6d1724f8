#pragma once
/// @file
/// The guidance errors of SPEC §5, actual minus reference (the paper's `x1 ≜ r̄ − η` is a typo):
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

}  // namespace wayguide
