#include "wayguide/sim/environment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace wayguide {
namespace {

// Distance of a point given per-axis "outside" amounts q (positive: outside along that axis).
template <int N>
double box_like_distance(const Eigen::Matrix<double, N, 1>& q) {
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

struct DistanceVisitor {
  const Vector3& p;
  double operator()(const BoxObstacle& b) const {
    const Vector3 center = 0.5 * (b.min_corner + b.max_corner);
    const Vector3 half = 0.5 * (b.max_corner - b.min_corner);
    return box_like_distance<3>((p - center).cwiseAbs() - half);
  }
  double operator()(const CylinderObstacle& c) const {
    const double radial = (p.head<2>() - c.center_xy).norm() - c.radius;
    const double zc = 0.5 * (c.z_min + c.z_max);
    const double axial = std::abs(p.z() - zc) - 0.5 * (c.z_max - c.z_min);
    return box_like_distance<2>(Eigen::Vector2d(radial, axial));
  }
  double operator()(const SphereObstacle& s) const { return (p - s.center).norm() - s.radius; }
};

}  // namespace

double signed_distance(const Obstacle& obstacle, const Vector3& p) {
  return std::visit(DistanceVisitor{p}, obstacle);
}

void validate_obstacle(const Obstacle& obstacle, std::size_t index) {
  std::ostringstream msg;
  msg << "obstacle " << index << ": ";
  if (const auto* b = std::get_if<BoxObstacle>(&obstacle)) {
    if (!b->min_corner.allFinite() || !b->max_corner.allFinite() ||
        !(b->max_corner.array() > b->min_corner.array()).all()) {
      msg << "a box needs finite corners with max > min on every axis";
      throw std::invalid_argument(msg.str());
    }
  } else if (const auto* c = std::get_if<CylinderObstacle>(&obstacle)) {
    if (!c->center_xy.allFinite() || !(std::isfinite(c->radius) && c->radius > 0.0) ||
        !std::isfinite(c->z_min) || !std::isfinite(c->z_max) || !(c->z_max > c->z_min)) {
      msg << "a cylinder needs a finite centre, radius > 0 and z_max > z_min, got radius "
          << c->radius;
      throw std::invalid_argument(msg.str());
    }
  } else if (const auto* s = std::get_if<SphereObstacle>(&obstacle)) {
    if (!s->center.allFinite() || !(std::isfinite(s->radius) && s->radius > 0.0)) {
      msg << "a sphere needs a finite centre and radius > 0, got radius " << s->radius;
      throw std::invalid_argument(msg.str());
    }
  }
}

double Environment::distance(const Vector3& p) const {
  double d = std::numeric_limits<double>::infinity();
  for (const Obstacle& o : obstacles) d = std::min(d, signed_distance(o, p));
  return d;
}

bool Environment::inside_bounds(const Vector3& p) const {
  if (!bounds) return true;
  return (p.array() >= bounds->first.array()).all() && (p.array() <= bounds->second.array()).all();
}

void Environment::validate() const {
  for (std::size_t i = 0; i < obstacles.size(); ++i) validate_obstacle(obstacles[i], i);
  if (bounds && !(bounds->second.array() > bounds->first.array()).all())
    throw std::invalid_argument("environment.bounds: max must be > min on every axis");
  if (!(std::isfinite(vehicle_radius) && vehicle_radius >= 0.0))
    throw std::invalid_argument("environment.vehicle_radius must be >= 0");
  if (!(std::isfinite(safety_clearance) && safety_clearance >= 0.0))
    throw std::invalid_argument("environment.safety_clearance must be >= 0");
}

}  // namespace wayguide
