#pragma once
/// @file
/// The stabilising inner loops of the paper (eqs 4–5, docs/model.md §2): a position law that turns the
/// guidance's position command into a force command, the desired attitude from that force and the
/// heading command, and an attitude law that turns the attitude error into a torque command; the
/// mixer turns thrust and torque into rotor spin commands.

#include <string>

#include "wayguide/fields.hpp"
#include "wayguide/vehicle/mixer.hpp"
#include "wayguide/vehicle/params.hpp"
#include "wayguide/vehicle/state.hpp"

namespace wayguide {

/// What a guidance law commands: position (ground, m) and heading (rad).
struct GuidanceCommand {
  Vector3 position_g = Vector3::Zero();  ///< r̄
  double heading = 0.0;                  ///< ψ̄
};

/// How the total thrust is taken from the force command `f̄` (docs/model.md §2).
enum class ThrustMode {
  Norm,        ///< T = ‖f̄‖ (default)
  Projection,  ///< T = f̄ · z_b
};

/// Diagonal gains of eqs 4–5 (docs/model.md §2 defaults).
struct InnerLoopGains {
  Vector3 K1{60.0, 60.0, 3.0};  ///< attitude stiffness, 1/s²
  Vector3 K2{15.0, 15.0, 4.5};  ///< attitude damping, 1/s
  Vector3 K3{3.0, 3.0, 3.0};    ///< position stiffness, 1/s²
  Vector3 K4{4.5, 4.5, 4.5};    ///< position damping, 1/s
  ThrustMode thrust_mode = ThrustMode::Norm;

  /// The fields, once (wayguide/fields.hpp): file keys, units, rules and meanings, from which
  /// validate(), the scenario reader and the table in docs/scenarios.md follow. The gains are
  /// diagonal matrices: a message names entry i as "(i+1,i+1)".
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    static const FieldChoices<ThrustMode> thrust_modes = {{"norm", ThrustMode::Norm},
                                                          {"projection", ThrustMode::Projection}};
    v.field({"K1", "1/s²", "attitude stiffness of eq. (4), diagonal", FieldRule::Positive, true},
            self.K1);
    v.field({"K2", "1/s", "attitude damping of eq. (4), diagonal", FieldRule::Positive, true},
            self.K2);
    v.field({"K3", "1/s²", "position stiffness of eq. (5), diagonal", FieldRule::Positive, true},
            self.K3);
    v.field({"K4", "1/s", "position damping of eq. (5), diagonal", FieldRule::Positive, true},
            self.K4);
    v.choice({"thrust", "", "`norm`: T = ‖f̄‖; `projection`: T = f̄·z_b"}, self.thrust_mode,
             thrust_modes);
  }

  /// Throws std::invalid_argument naming the gain and the bad value.
  void validate() const;
};

/// Everything the inner loops computed in one step, for logging.
struct InnerLoopOutput {
  RotorCommand rotors;
  Vector3 force_command_g = Vector3::Zero();   ///< f̄, N
  Vector3 torque_command_b = Vector3::Zero();  ///< τ̄, N m
  double thrust = 0.0;                         ///< T, N
};

/// The role of the inner loops: from the plant state and the guidance command to rotor commands.
class InnerLoop {
 public:
  virtual ~InnerLoop() = default;
  virtual InnerLoopOutput compute(const PlantState& state,
                                  const GuidanceCommand& command) const = 0;
};

/// Position law (5), desired attitude in the 1-2-3 convention, attitude law (4), mixer.
class CascadedInnerLoop final : public InnerLoop {
 public:
  /// `vehicle` is what the inner loops believe of the vehicle (mass, inertia, geometry).
  CascadedInnerLoop(const VehicleParams& vehicle, const InnerLoopGains& gains);

  InnerLoopOutput compute(const PlantState& state, const GuidanceCommand& command) const override;

  const InnerLoopGains& gains() const { return gains_; }

 private:
  VehicleParams vehicle_;
  InnerLoopGains gains_;
  Mixer mixer_;
};

/// Heading ψ = α3(D^{b/g}) and its rate from the 1-2-3 kinematics (docs/model.md §2).
struct HeadingMeasurement {
  double heading = 0.0;       ///< rad, in (−π, π]
  double heading_rate = 0.0;  ///< rad/s
};
HeadingMeasurement measure_heading(const PlantState& state);

}  // namespace wayguide
