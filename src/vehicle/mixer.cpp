#include "wayguide/vehicle/mixer.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace wayguide {

Mixer::Mixer(const VehicleParams& params)
    : thrust_coefficient_(params.rotor.thrust_coefficient),
      min_thrust_(params.rotor.thrust_coefficient * params.rotor.min_speed *
                  params.rotor.min_speed),
      max_thrust_(params.rotor.thrust_coefficient * params.rotor.max_speed *
                  params.rotor.max_speed) {
  constexpr double kPi = 3.14159265358979323846;
  const double a = params.half_frontal_angle;
  const double l = params.arm_length;
  const double yaw_ratio = params.rotor.drag_coefficient / params.rotor.thrust_coefficient;
  const double angle[kRotorCount] = {a, kPi - a, kPi + a, -a};
  const double spin[kRotorCount] = {1.0, -1.0, 1.0, -1.0};
  for (int i = 0; i < kRotorCount; ++i) {
    allocation_(0, i) = 1.0;
    allocation_(1, i) = l * std::sin(angle[i]);
    allocation_(2, i) = -l * std::cos(angle[i]);
    allocation_(3, i) = spin[i] * yaw_ratio;
  }
  allocation_inverse_ = allocation_.inverse();
}

RotorCommand Mixer::mix(double thrust, const Vector3& torque_b) const {
  const Eigen::Vector4d wrench(thrust, torque_b.x(), torque_b.y(), torque_b.z());
  const Eigen::Vector4d f = allocation_inverse_ * wrench;
  RotorCommand cmd;
  for (int i = 0; i < kRotorCount; ++i) {
    // NaN compares false both ways: it is clamped to the lower limit and flagged.
    double fi = f[i];
    bool saturated = false;
    if (!(fi >= min_thrust_)) {
      fi = min_thrust_;
      saturated = true;
    } else if (fi > max_thrust_) {
      fi = max_thrust_;
      saturated = true;
    }
    cmd.speed[static_cast<std::size_t>(i)] = std::sqrt(fi / thrust_coefficient_);
    cmd.saturated[static_cast<std::size_t>(i)] = saturated;
  }
  return cmd;
}

Eigen::Vector4d Mixer::wrench_from_speeds(const RotorArray& speed) const {
  Eigen::Vector4d f;
  for (int i = 0; i < kRotorCount; ++i) {
    const double w = speed[static_cast<std::size_t>(i)];
    f[i] = thrust_coefficient_ * w * w;
  }
  return allocation_ * f;
}

}  // namespace wayguide
