#include "wayguide/vehicle/params.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace wayguide {

void RotorParams::validate() const {
  validate_fields(*this, "rotor");
  if (!(min_speed < max_speed)) {
    std::ostringstream msg;
    msg << "rotor.min_speed must be in [0, max_speed), got " << min_speed;
    throw std::invalid_argument(msg.str());
  }
}

void VehicleParams::validate() const {
  // The rotor's rules after the vehicle's own (validate_fields checks the nested rotor too).
  validate_fields(*this, "vehicle");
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
