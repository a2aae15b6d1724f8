#pragma once
// Guidance laws written in Python: a registry builder that makes, for every run, a C++ Guidance
// calling the Python object's reset() and update() with the GIL held around each call.

#include <pybind11/pybind11.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "wayguide/scenario/guidance_registry.hpp"

namespace wayguide::python {

/// What a Python law's update() receives as `state`: the measured vehicle state.
struct StateView {
  Vector3 position;      ///< r_g, m
  Vector3 velocity;      ///< v_g, m/s
  Vector3 attitude;      ///< 1-2-3 angles (α1, α2, α3) of D^{b/g}, rad
  Vector3 rates;         ///< w_b, rad/s
  double heading = 0.0;  ///< ψ, rad
  double heading_rate = 0.0;
};

/// What it receives as `reference`: η, η̇, η̈ split into position and heading, and the mission.
struct ReferenceView {
  Vector3 position, velocity, acceleration;
  double heading = 0.0, heading_rate = 0.0, heading_acceleration = 0.0;
  Eigen::Vector4d target;  ///< the active waypoint (x, y, z, ψ unwrapped)
  std::size_t waypoint = 0;
};

/// Thrown out of the simulator when a Python law raised; wayguide.run re-raises it as
/// wayguide.GuidanceError, a campaign writes it as the run's reason.
class PythonGuidanceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A C++ Guidance that calls `law`'s reset() and update() (the GIL held around each call).
std::unique_ptr<Guidance> python_guidance(pybind11::object law, std::string name);

/// A registry builder that calls `factory(**params)` (params from the scenario's
/// guidance.<name> mapping) for every run: each run has its own law object.
scenario::GuidanceBuilder python_builder(pybind11::object factory, const std::string& name);

}  // namespace wayguide::python
