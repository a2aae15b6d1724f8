#pragma once
/// @file
/// The state of the 6-DOF plant (docs/model.md §1).

#include <array>

#include "wayguide/math/rotation.hpp"

namespace wayguide {

constexpr int kRotorCount = 4;
using RotorArray = std::array<double, kRotorCount>;

/// Full plant state. Frames are in the names: `_g` ground (z up), `_b` body.
struct PlantState {
  Vector3 r_g = Vector3::Zero();       ///< position of the centre of mass, m
  Vector3 v_g = Vector3::Zero();       ///< velocity, m/s
  Matrix3 D_bg = Matrix3::Identity();  ///< attitude D^{b/g}: r_b = D_bg r_g
  Vector3 w_b = Vector3::Zero();       ///< angular velocity of b w.r.t. g, in b, rad/s
  RotorArray rotor_speed{};            ///< ω_i, rad/s

  /// True when every entry is finite.
  bool all_finite() const;
};

/// Rotor spin commands `ω̄_i`, held over a simulation step, rad/s.
struct RotorCommand {
  RotorArray speed{};
  std::array<bool, kRotorCount> saturated{};  ///< thrust clamped by the mixer this step
};

/// A force in ground coordinates and a torque in body coordinates.
struct Wrench {
  Vector3 force_g = Vector3::Zero();   ///< N
  Vector3 torque_b = Vector3::Zero();  ///< N m
};

}  // namespace wayguide
