#pragma once
/// @file
/// What a mission is made of before it is a waypoint sequence: places to visit (in no particular
/// order, for the planners) and where the ground frame lies on the earth. The mission files
/// (scenario/mission_file.hpp) read them; the planners take them as typed input.

#include <string>

#include "wayguide/guidance/waypoint_supervisor.hpp"

namespace wayguide {

/// Latitude and longitude in degrees, altitude in metres.
struct GeodeticPoint {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude_m = 0.0;
};

/// A place to visit: a name for messages and tables, and the pose to reach there.
struct Place {
  std::string name;
  Waypoint pose;
};

}  // namespace wayguide
