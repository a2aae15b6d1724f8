#pragma once
/// @file
/// Physical parameters of the x-shaped quadrotor (docs/model.md §1, the paper's Table 1).

#include <string>

#include "wayguide/math/rotation.hpp"

namespace wayguide {

/// Rotor and propeller model (not in the paper; docs/model.md §1 sets the defaults).
struct RotorParams {
  double thrust_coefficient = 1.0e-5;  ///< k_f, thrust = k_f ω², N s²
  double drag_coefficient = 1.5e-7;    ///< k_τ, reaction torque = ±k_τ ω², N m s²
  double min_speed = 0.0;              ///< rad/s
  double max_speed = 900.0;            ///< rad/s
  double time_constant = 0.02;         ///< τ_m of ω̇ = (ω̄ − ω)/τ_m, s

  /// Throws std::invalid_argument naming the field and the bad value.
  void validate() const;
};

/// Rigid-body and geometry parameters.
struct VehicleParams {
  double mass = 1.0;                                ///< m, kg
  Vector3 inertia_diagonal{0.015, 0.015, 0.03};     ///< diag(J_b), kg m²
  double gravity = 9.81;                            ///< g, m/s²
  double arm_length = 0.25;                         ///< l, m
  double half_frontal_angle = 0.78539816339744831;  ///< rad; rotors at ±a and π ± a
  RotorParams rotor;

  /// Throws std::invalid_argument naming the field and the bad value.
  void validate() const;

  /// Rotor spin that holds the vehicle in hover, rad/s.
  double hover_rotor_speed() const;
};

}  // namespace wayguide
