#include "wayguide/vehicle/params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace wayguide {
namespace {

void require_positive(const char* field, double value) {
  if (!(std::isfinite(value) && value > 0.0)) {
    std::ostringstream msg;
    msg << field << " must be > 0, got " << value;
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

void RotorParams::validate() const {
  require_positive("rotor.thrust_coefficient", thrust_coefficient);
  require_positive("rotor.drag_coefficient", drag_coefficient);
  require_positive("rotor.max_speed", max_speed);
  require_positive("rotor.time_constant", time_constant);
  if (!(std::isfinite(min_speed) && min_speed >= 0.0 && min_speed < max_speed)) {
    std::ostringstream msg;
    msg << "rotor.min_speed must be in [0, max_speed), got " << min_speed;
    throw std::invalid_argument(msg.str());
  }
}

void VehicleParams::validate() const {
  require_positive("vehicle.mass", mass);
  require_positive("vehicle.inertia[0]", inertia_diagonal.x());
  require_positive("vehicle.inertia[1]", inertia_diagonal.y());
  require_positive("vehicle.inertia[2]", inertia_diagonal.z());
  require_positive("vehicle.gravity", gravity);
  require_positive("vehicle.arm_length", arm_length);
  require_positive("vehicle.half_frontal_angle", half_frontal_angle);
  if (half_frontal_angle >= 1.5707963267948966) {
    std::ostringstream msg;
    msg << "vehicle.half_frontal_angle must be < pi/2, got " << half_frontal_angle;
    throw std::invalid_argument(msg.str());
  }
  rotor.validate();
  const double max_thrust = 4.0 * rotor.thrust_coefficient * rotor.max_speed * rotor.max_speed;
  if (max_thrust <= mass * gravity) {
    std::ostringstream msg;
    msg << "the rotors cannot lift the vehicle: 4 k_f max_speed^2 = " << max_thrust
        << " N <= m g = " << mass * gravity << " N";
    throw std::invalid_argument(msg.str());
  }
}

double VehicleParams::hover_rotor_speed() const {
  return std::sqrt(mass * gravity / (4.0 * rotor.thrust_coefficient));
}

}  // namespace wayguide
