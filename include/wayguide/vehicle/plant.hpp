#pragma once
/// @file
/// The 6-DOF multirotor with first-order rotors (eqs 1–3, docs/model.md §1).

#include "wayguide/vehicle/disturbance.hpp"
#include "wayguide/vehicle/mixer.hpp"
#include "wayguide/vehicle/params.hpp"
#include "wayguide/vehicle/state.hpp"

namespace wayguide {

/// Time derivative of a PlantState.
struct PlantDerivative {
  Vector3 r_g;
  Vector3 v_g;
  Matrix3 D_bg;
  Vector3 w_b;
  RotorArray rotor_speed;
};

/// `ṙ = v`, `v̇ = f_c/m − g e3 + f_d/m` (1), `Ḋ = −[ω×]D` (2),
/// `ω̇ = J⁻¹([(Jω)×]ω + τ_c + τ_d)` (3), `ω̇_i = (ω̄_i − ω_i)/τ_m`. Pure.
PlantDerivative plant_derivative(const VehicleParams& params, const Mixer& mixer,
                                 const PlantState& state, const RotorCommand& command,
                                 const Wrench& disturbance);

/// The role of the plant in the simulator: advance the state over one step.
class Plant {
 public:
  virtual ~Plant() = default;

  /// Advances `state` from `t` to `t + dt` (s) with `command` held and `disturbance` evaluated
  /// wherever the integrator needs it.
  virtual void step(double t, double dt, const RotorCommand& command,
                    const Disturbance& disturbance, PlantState& state) const = 0;
};

/// Classic RK4 on eqs 1–3 with the rotor lag; the attitude is brought back onto SO(3) after
/// every step and rotor spins are kept inside their limits.
class MultirotorPlant final : public Plant {
 public:
  explicit MultirotorPlant(const VehicleParams& params);  ///< validates params

  void step(double t, double dt, const RotorCommand& command, const Disturbance& disturbance,
            PlantState& state) const override;

  const VehicleParams& params() const { return params_; }
  const Mixer& mixer() const { return mixer_; }

  /// Level, at rest at `r_g` with heading `heading` (rad), rotors at hover speed (docs/model.md §1).
  PlantState hover_state(const Vector3& r_g, double heading) const;

 private:
  VehicleParams params_;
  Mixer mixer_;
};

}  // namespace wayguide
