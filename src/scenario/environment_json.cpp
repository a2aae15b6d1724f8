#include "wayguide/scenario/environment_json.hpp"

#include <variant>

namespace wayguide::scenario {

nlohmann::json environment_json(const Environment& env) {
  const auto vec = [](const Vector3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  nlohmann::json j;
  if (env.bounds) j["bounds"] = {{"min", vec(env.bounds->first)}, {"max", vec(env.bounds->second)}};
  j["vehicle_radius"] = env.vehicle_radius;
  j["safety_clearance"] = env.safety_clearance;
  nlohmann::json obstacles = nlohmann::json::array();
  for (const Obstacle& o : env.obstacles) {
    if (const auto* b = std::get_if<BoxObstacle>(&o)) {
      obstacles.push_back(
          {{"type", "box"}, {"min", vec(b->min_corner)}, {"max", vec(b->max_corner)}});
    } else if (const auto* c = std::get_if<CylinderObstacle>(&o)) {
      obstacles.push_back({{"type", "cylinder"},
                           {"center", {c->center_xy.x(), c->center_xy.y()}},
                           {"radius", c->radius},
                           {"z_min", c->z_min},
                           {"z_max", c->z_max}});
    } else if (const auto* s = std::get_if<SphereObstacle>(&o)) {
      obstacles.push_back({{"type", "sphere"}, {"center", vec(s->center)}, {"radius", s->radius}});
    }
  }
  j["obstacles"] = obstacles;
  return j;
}

}  // namespace wayguide::scenario
