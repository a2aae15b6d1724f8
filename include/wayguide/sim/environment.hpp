#pragma once
/// @file
/// The obstacle world: workspace bounds, axis-aligned boxes, vertical cylinders and spheres, with
/// exact signed distances (negative inside). Used by the planners, the MPC's keep-out constraints
/// and the simulator's collision check.

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "wayguide/math/rotation.hpp"

namespace wayguide {

struct BoxObstacle {
  Vector3 min_corner = Vector3::Zero();  ///< m
  Vector3 max_corner = Vector3::Zero();  ///< m
};

/// A vertical cylinder from z_min to z_max.
struct CylinderObstacle {
  Eigen::Vector2d center_xy = Eigen::Vector2d::Zero();  ///< m
  double radius = 0.0;                                  ///< m
  double z_min = 0.0;                                   ///< m
  double z_max = 0.0;                                   ///< m
};

struct SphereObstacle {
  Vector3 center = Vector3::Zero();  ///< m
  double radius = 0.0;               ///< m
};

using Obstacle = std::variant<BoxObstacle, CylinderObstacle, SphereObstacle>;

/// Exact signed distance (m) from `p` to the obstacle's surface; negative inside.
double signed_distance(const Obstacle& obstacle, const Vector3& p);

/// Throws std::invalid_argument when the obstacle is degenerate or not finite.
void validate_obstacle(const Obstacle& obstacle, std::size_t index);

struct Environment {
  std::optional<std::pair<Vector3, Vector3>> bounds;  ///< workspace (min, max), m
  std::vector<Obstacle> obstacles;
  double vehicle_radius = 0.0;    ///< radius of the sphere that holds the vehicle, m
  double safety_clearance = 0.0;  ///< required distance between that sphere and any obstacle, m

  /// Signed distance from `p` to the nearest obstacle surface (+inf without obstacles).
  double distance(const Vector3& p) const;
  /// Distance from the vehicle's sphere at `p` to the nearest obstacle surface.
  double clearance(const Vector3& p) const { return distance(p) - vehicle_radius; }
  bool inside_bounds(const Vector3& p) const;
  bool empty() const { return obstacles.empty() && !bounds; }
  void validate() const;
};

}  // namespace wayguide
