#pragma once
/// @file
/// Rotor allocation of the x-shaped quadrotor (docs/model.md §1).
///
/// Rotors sit at body angles `a, π − a, π + a, −a` from body x (a = half frontal angle), numbered
/// counter-clockwise seen from above; rotors 1 and 3 (one diagonal) have a reaction torque along
/// +z_b, rotors 2 and 4 along −z_b. The allocation matrix `A` maps rotor thrusts `f` (N) to
/// `(T, τ1, τ2, τ3)` (N, N m): `T = Σ f_i`, `τ = Σ p_i × (0, 0, f_i) + σ_i (k_τ/k_f) f_i e3`.

#include <Eigen/Core>

#include "wayguide/vehicle/params.hpp"
#include "wayguide/vehicle/state.hpp"

namespace wayguide {

class Mixer {
 public:
  explicit Mixer(const VehicleParams& params);

  /// Rotor spin commands for a total thrust (N, along z_b) and a body torque (N m). Each rotor
  /// thrust is clamped to `[k_f ω_min², k_f ω_max²]`; clamped rotors are flagged.
  RotorCommand mix(double thrust, const Vector3& torque_b) const;

  /// `(T, τ1, τ2, τ3)` produced by rotors spinning at `speed` (rad/s).
  Eigen::Vector4d wrench_from_speeds(const RotorArray& speed) const;

  const Eigen::Matrix4d& allocation() const { return allocation_; }

 private:
  Eigen::Matrix4d allocation_;
  Eigen::Matrix4d allocation_inverse_;
  double thrust_coefficient_;
  double min_thrust_;
  double max_thrust_;
};

}  // namespace wayguide
