#pragma once
/// @file
/// Physical parameters of the x-shaped quadrotor (docs/model.md §1, the paper's Table 1).

#include <string>

#include "wayguide/fields.hpp"
#include "wayguide/math/rotation.hpp"

namespace wayguide {

/// Rotor and propeller model (not in the paper; docs/model.md §1 sets the defaults).
struct RotorParams {
  double thrust_coefficient = 1.0e-5;  ///< k_f, thrust = k_f ω², N s²
  double drag_coefficient = 1.5e-7;    ///< k_τ, reaction torque = ±k_τ ω², N m s²
  double min_speed = 0.0;              ///< rad/s
  double max_speed = 900.0;            ///< rad/s
  double time_constant = 0.02;         ///< τ_m of ω̇ = (ω̄ − ω)/τ_m, s

  /// The fields, once (wayguide/fields.hpp): file keys, units, rules and meanings, from which
  /// validate(), the scenario reader and the table in docs/scenarios.md follow.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"thrust_coefficient", "N s²", "k_f: a rotor's thrust is k_f ω²", FieldRule::Positive},
            self.thrust_coefficient);
    v.field(
        {"drag_coefficient", "N m s²", "k_τ: its reaction torque is ±k_τ ω²", FieldRule::Positive},
        self.drag_coefficient);
    v.field({"min_speed", "rad/s", "slowest spin, below `max_speed`", FieldRule::NonNegative},
            self.min_speed);
    v.field({"max_speed", "rad/s", "fastest spin", FieldRule::Positive}, self.max_speed);
    v.field({"time_constant", "s", "τ_m of ω̇ = (ω̄ − ω)/τ_m", FieldRule::Positive},
            self.time_constant);
  }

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

  /// The fields, once (wayguide/fields.hpp).
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"mass", "kg", "m", FieldRule::Positive}, self.mass);
    v.field({"inertia", "kg m²", "diag(J_b)", FieldRule::Positive}, self.inertia_diagonal);
    v.field({"gravity", "m/s²", "g", FieldRule::Positive}, self.gravity);
    v.field({"arm_length", "m", "l, from the centre to a rotor", FieldRule::Positive},
            self.arm_length);
    v.field({"half_frontal_angle", "rad", "a: rotors at ±a and π ± a from x_b; below pi/2",
             FieldRule::Positive},
            self.half_frontal_angle);
    v.nested("rotor", self.rotor);
  }

  /// Throws std::invalid_argument naming the field and the bad value.
  void validate() const;

  /// Rotor spin that holds the vehicle in hover, rad/s.
  double hover_rotor_speed() const;
};

}  // namespace wayguide
