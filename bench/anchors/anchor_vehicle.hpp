#pragma once
// The two anchors of the closed-loop benchmark fly the same vehicle as wayguide (VehicleParams'
// defaults: mass, inertia, arm, rotor coefficients and limits) with the same minimal controller:
// a PD loop on position and attitude, the x-quadrotor's allocation and per-rotor thrust clamps.
// Neither has rotor lag, a disturbance, a reference filter or a supervisor: they are the floor a
// closed-loop step of this vehicle can reach, hand-written (Eigen) and in a physics engine.

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>

#include "wayguide/vehicle/params.hpp"

namespace wayguide::bench {

/// Four rotor thrusts from a PD loop; the plant turns them into a body wrench.
class AnchorController {
 public:
  explicit AnchorController(const VehicleParams& v) : v_(v) {
    constexpr double kPi = 3.14159265358979323846;
    const double a = v.half_frontal_angle;
    const double angle[4] = {a, kPi - a, kPi + a, -a};
    const double spin[4] = {1.0, -1.0, 1.0, -1.0};
    for (int i = 0; i < 4; ++i) {
      allocation_(0, i) = 1.0;
      allocation_(1, i) = v.arm_length * std::sin(angle[i]);
      allocation_(2, i) = -v.arm_length * std::cos(angle[i]);
      allocation_(3, i) = spin[i] * v.rotor.drag_coefficient / v.rotor.thrust_coefficient;
    }
    inverse_ = allocation_.inverse();
    max_thrust_ = v.rotor.thrust_coefficient * v.rotor.max_speed * v.rotor.max_speed;
  }

  /// Rotor thrusts (N) that bring the vehicle at (r, v, R body→ground, ω_b) to `target`, level.
  Eigen::Vector4d thrusts(const Eigen::Vector3d& r, const Eigen::Vector3d& vel,
                          const Eigen::Matrix3d& R, const Eigen::Vector3d& w,
                          const Eigen::Vector3d& target) const {
    const Eigen::Vector3d f =
        v_.mass * (-4.0 * (r - target) - 3.0 * vel + Eigen::Vector3d(0.0, 0.0, v_.gravity));
    const Eigen::Vector3d z_b = R.col(2);
    const Eigen::Vector3d z_d = f.normalized();
    // Tilt error z_b × z_d in body axes, and heading held at zero through R(1, 0) ≈ sin ψ.
    Eigen::Vector3d e = R.transpose() * z_b.cross(z_d);
    e.z() = -R(1, 0);
    const Eigen::Vector3d torque = v_.inertia_diagonal.cwiseProduct(64.0 * e - 16.0 * w);
    Eigen::Vector4d wrench;
    wrench << f.dot(z_b), torque;
    return (inverse_ * wrench).cwiseMax(0.0).cwiseMin(max_thrust_);
  }

  /// (T, τ1, τ2, τ3) of the rotor thrusts.
  Eigen::Vector4d wrench(const Eigen::Vector4d& thrusts) const { return allocation_ * thrusts; }

  const VehicleParams& vehicle() const { return v_; }

 private:
  VehicleParams v_;
  Eigen::Matrix4d allocation_;
  Eigen::Matrix4d inverse_;
  double max_thrust_ = 0.0;
};

/// Targets the anchors cycle through (the paper's waypoints, roughly), one per 1,000 steps.
inline Eigen::Vector3d anchor_target(long step) {
  static const std::array<Eigen::Vector3d, 4> kTargets = {
      Eigen::Vector3d(0.0, 0.0, 1.0), Eigen::Vector3d(1.0, 0.0, 1.5),
      Eigen::Vector3d(1.0, 1.0, 1.0), Eigen::Vector3d(0.0, 1.0, 0.5)};
  return kTargets[static_cast<std::size_t>(step / 1000) % kTargets.size()];
}

}  // namespace wayguide::bench
