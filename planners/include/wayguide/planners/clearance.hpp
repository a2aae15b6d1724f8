#pragma once
/// @file
/// Exact clearance of straight segments, the one geometric test every planner stage uses.
///
/// Each obstacle is convex, so its signed distance is a convex function of the position, and so of
/// the parameter t ∈ [0, 1] along a segment a + t (b − a). Its minimum over the segment is found
/// by golden-section search; because a distance is 1-Lipschitz, the value at the centre of the
/// final bracket minus half the bracket's length (m) is a certified lower bound on that minimum.

#include <cstddef>

#include "wayguide/sim/environment.hpp"

namespace wayguide::planners {

/// Lower bound (m) on min over the segment [a, b] of `environment.clearance(p)` (the distance from
/// the vehicle's sphere at p to the nearest obstacle surface), within `resolution` m of the true
/// minimum. +inf without obstacles.
double segment_clearance(const Environment& environment, const Vector3& a, const Vector3& b,
                         double resolution);

/// True when the clearance along the whole segment is at least `required_clearance` (m), proved
/// by the same bound; stops evaluating as soon as the answer is known.
bool segment_is_clear(const Environment& environment, const Vector3& a, const Vector3& b,
                      double required_clearance, double resolution);

/// Index of the obstacle nearest to `p` (environment.obstacles must not be empty).
std::size_t nearest_obstacle(const Environment& environment, const Vector3& p);

/// "box", "cylinder" or "sphere".
const char* obstacle_kind(const Obstacle& obstacle);

}  // namespace wayguide::planners
