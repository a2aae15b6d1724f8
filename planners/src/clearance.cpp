#include "wayguide/planners/clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wayguide::planners {
namespace {

// Certified lower bound on min_{t∈[0,1]} f(a + t d) for a convex, 1-Lipschitz f, within
// `resolution` of the true minimum. Returns early, with a weaker bound that is still ≥ `enough`,
// once the bound proves f ≥ `enough` on the whole segment.
template <typename F>
double convex_segment_minimum(const F& f, const Vector3& a, const Vector3& d, double length,
                              double resolution, double enough) {
  const double fmid = f(a + 0.5 * d);
  // f ≥ f(mid) − length/2 along the whole segment: far obstacles are settled by one evaluation.
  if (fmid - 0.5 * length >= enough || length <= resolution) return fmid - 0.5 * length;
  constexpr double kInvPhi = 0.6180339887498949;
  double lo = 0.0, hi = 1.0;
  double x1 = hi - kInvPhi, x2 = kInvPhi;
  double f1 = f(a + x1 * d), f2 = f(a + x2 * d);
  while ((hi - lo) * length > resolution) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kInvPhi * (hi - lo);
      f1 = f(a + x1 * d);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kInvPhi * (hi - lo);
      f2 = f(a + x2 * d);
    }
    // A minimiser stays in [lo, hi] (convexity), within (hi − lo)·length of any point there.
    if (std::min(f1, f2) - (hi - lo) * length >= enough)
      return std::min(f1, f2) - (hi - lo) * length;
  }
  return f(a + 0.5 * (lo + hi) * d) - 0.5 * (hi - lo) * length;
}

double segment_clearance_impl(const Environment& environment, const Vector3& a, const Vector3& b,
                              double resolution, double enough) {
  const Vector3 d = b - a;
  const double length = d.norm();
  const double target = enough + environment.vehicle_radius;
  double lowest = std::numeric_limits<double>::infinity();
  for (const Obstacle& obstacle : environment.obstacles) {
    const auto f = [&obstacle](const Vector3& p) { return signed_distance(obstacle, p); };
    lowest = std::min(
        lowest, convex_segment_minimum(f, a, d, length, resolution, std::min(target, lowest)));
    if (std::isfinite(target) && lowest < target)
      return lowest - environment.vehicle_radius;  // already fails the test asked for
  }
  return lowest - environment.vehicle_radius;
}

}  // namespace

double segment_clearance(const Environment& environment, const Vector3& a, const Vector3& b,
                         double resolution) {
  return segment_clearance_impl(environment, a, b, resolution,
                                std::numeric_limits<double>::infinity());
}

bool segment_is_clear(const Environment& environment, const Vector3& a, const Vector3& b,
                      double required_clearance, double resolution) {
  return segment_clearance_impl(environment, a, b, resolution, required_clearance) >=
         required_clearance;
}

std::size_t nearest_obstacle(const Environment& environment, const Vector3& p) {
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < environment.obstacles.size(); ++i) {
    const double d = signed_distance(environment.obstacles[i], p);
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

const char* obstacle_kind(const Obstacle& obstacle) {
  if (std::holds_alternative<BoxObstacle>(obstacle)) return "box";
  if (std::holds_alternative<CylinderObstacle>(obstacle)) return "cylinder";
  return "sphere";
}

}  // namespace wayguide::planners
