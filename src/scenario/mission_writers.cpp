#include "wayguide/scenario/mission_file.hpp"

#include <cmath>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "mission_items.hpp"

namespace wayguide::scenario {

using namespace mission_detail;

namespace {

GeodeticPoint from_ecef(const Vector3& e) {
  // Bowring's iteration; ten rounds reach double precision for any height a mission has.
  const double p = std::hypot(e.x(), e.y());
  const double lon = std::atan2(e.y(), e.x());
  double lat = std::atan2(e.z(), p * (1.0 - kWgs84E2));
  double h = 0.0;
  for (int k = 0; k < 10; ++k) {
    const double n = kWgs84A / std::sqrt(1.0 - kWgs84E2 * std::sin(lat) * std::sin(lat));
    h = p / std::cos(lat) - n;
    lat = std::atan2(e.z(), p * (1.0 - kWgs84E2 * n / (n + h)));
  }
  return {lat * 180.0 / kPi, lon * 180.0 / kPi, h};
}

double yaw_degrees(double heading) {
  // Wrapped first (exactly, by the IEEE remainder): a heading of 1e308 rad is a direction, but
  // 1e308 * 180 / π overflowed and wrote NaN.
  const double wrapped = std::abs(heading) > kPi ? std::remainder(heading, 2.0 * kPi) : heading;
  double yaw = 90.0 - wrapped * 180.0 / kPi;
  yaw = std::fmod(yaw, 360.0);
  return yaw < 0.0 ? yaw + 360.0 : yaw;
}

// No exported mission holds NaN or inf: a waypoint whose numbers are not finite is refused with
// its index, before anything is written.
void check_finite(const Waypoint& w, std::size_t index) {
  const double values[] = {w.position_g.x(), w.position_g.y(), w.position_g.z(), w.heading,
                           w.hold_time};
  const char* names[] = {"x", "y", "z", "heading", "hold time"};
  for (std::size_t i = 0; i < std::size(values); ++i) {
    if (!std::isfinite(values[i])) {
      throw std::invalid_argument("mission writer: waypoint " + std::to_string(index + 1) +
                                  ": its " + names[i] + " is not finite (" +
                                  std::to_string(values[i]) + ")");
    }
  }
}

}  // namespace

GeodeticPoint local_to_geodetic(const GeodeticPoint& home, const Vector3& position) {
  const double lat = home.latitude_deg * kPi / 180.0;
  const double lon = home.longitude_deg * kPi / 180.0;
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  const Vector3 origin = to_ecef(home);
  // ENU → ECEF; the up component u is found so that the point lies at home's height.
  const auto ecef_of = [&](double u) {
    const double x = position.x(), y = position.y();
    return Vector3(origin.x() - so * x - sl * co * y + cl * co * u,
                   origin.y() + co * x - sl * so * y + cl * so * u, origin.z() + cl * y + sl * u);
  };
  double u = 0.0;
  GeodeticPoint g;
  for (int k = 0; k < 8; ++k) {
    g = from_ecef(ecef_of(u));
    u -= g.altitude_m - home.altitude_m;
  }
  g = from_ecef(ecef_of(u));
  g.altitude_m = home.altitude_m + position.z();
  return g;
}

std::string write_qgc_plan(const GeodeticPoint& home, const std::vector<Waypoint>& sequence,
                           double hover_speed) {
  nlohmann::json items = nlohmann::json::array();
  double speed = hover_speed;
  int id = 1;
  for (std::size_t i = 0; i < sequence.size(); ++i) check_finite(sequence[i], i);
  for (const Waypoint& w : sequence) {
    if (std::isfinite(w.speed) && w.speed != speed) {
      speed = w.speed;
      items.push_back({{"type", "SimpleItem"},
                       {"command", 178},
                       {"frame", 2},
                       {"doJumpId", id++},
                       {"autoContinue", true},
                       {"params", {1, speed, -1, 0, 0, 0, 0}}});
    }
    const GeodeticPoint g = local_to_geodetic(home, w.position_g);
    const double z = w.position_g.z();
    items.push_back(
        {{"type", "SimpleItem"},
         {"command", kNavWaypoint},
         {"frame", 3},
         {"doJumpId", id++},
         {"autoContinue", true},
         {"AltitudeMode", 1},
         {"Altitude", z},
         {"AMSLAltAboveTerrain", nullptr},
         {"params",
          {w.hold_time, 0, 0, yaw_degrees(w.heading), g.latitude_deg, g.longitude_deg, z}}});
  }
  nlohmann::json plan = {
      {"fileType", "Plan"},
      {"version", 1},
      {"groundStation", "wayguide"},
      {"geoFence",
       {{"circles", nlohmann::json::array()},
        {"polygons", nlohmann::json::array()},
        {"version", 2}}},
      {"rallyPoints", {{"points", nlohmann::json::array()}, {"version", 2}}},
      {"mission",
       {{"version", 2},
        {"firmwareType", 12},
        {"vehicleType", 2},
        {"cruiseSpeed", 15},
        {"hoverSpeed", hover_speed},
        {"plannedHomePosition", {home.latitude_deg, home.longitude_deg, home.altitude_m}},
        {"items", items}}}};
  return plan.dump(4) + "\n";
}

std::string write_qgc_wpl(const GeodeticPoint& home, const std::vector<Waypoint>& sequence) {
  std::string out = "QGC WPL 110\n";
  out += fmt::format("0\t1\t0\t16\t0\t0\t0\t0\t{}\t{}\t{}\t1\n", home.latitude_deg,
                     home.longitude_deg, home.altitude_m);
  std::size_t index = 1;
  double speed = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < sequence.size(); ++i) check_finite(sequence[i], i);
  for (const Waypoint& w : sequence) {
    if (std::isfinite(w.speed) && !(w.speed == speed)) {
      speed = w.speed;
      out += fmt::format("{}\t0\t2\t178\t1\t{}\t-1\t0\t0\t0\t0\t1\n", index++, speed);
    }
    const GeodeticPoint g = local_to_geodetic(home, w.position_g);
    out += fmt::format("{}\t0\t3\t16\t{}\t0\t0\t{}\t{}\t{}\t{}\t1\n", index++, w.hold_time,
                       yaw_degrees(w.heading), g.latitude_deg, g.longitude_deg, w.position_g.z());
  }
  return out;
}

}  // namespace wayguide::scenario
