#pragma once
/// @file
/// Parameters of the MPC guidance (docs/mpc.md): horizon, step, weights, constraint bounds,
/// Ipopt options and the disturbance observer of the offset-free variant. Every field has the
/// default the paper scenario is flown with; `validate()` names the field and the bad value.
/// The structs with a field list (wayguide/fields.hpp: MpcWeights, MpcConstraints,
/// ObserverParams, and MpcParams's own numbers) are read, checked and documented
/// (docs/mpc.md) from it; the solver's options, the horizon and the rules that no FieldRule
/// says stay hand-written.

#include <Eigen/Core>
#include <string>

#include "wayguide/fields.hpp"

namespace wayguide::mpc {

/// Cost weights per stage (docs/mpc.md, "Cost"). Channel order (x, y, z, ψ).
struct MpcWeights {
  Eigen::Vector4d tracking{20.0, 20.0, 20.0, 5.0};    ///< on (q − η)², 1/m², 1/rad²
  Eigen::Vector4d rate_tracking{1.0, 1.0, 1.0, 0.2};  ///< on (q̇ − η̇)², s²/m², s²/rad²
  /// On the command's rate ((u_k − u_{k−1})/h)², s²/m², s²/rad², per stage like the others, so
  /// that a change of the step h keeps its meaning (per stage it is command_rate/h/h on
  /// (u_k − u_{k−1})²: 100 per m² at h = 0.05 s). Large on purpose: the prediction model has no
  /// attitude dynamics, and a command that moves faster than the attitude loop can follow makes
  /// the closed loop oscillate (docs/mpc.md, "Tuning").
  Eigen::Vector4d command_rate{0.25, 0.25, 0.25, 0.05};
  double terminal = 10.0;      ///< multiplier of `tracking` and `rate_tracking` at stage N (≥ 1)
  double speed_slack = 1.0e3;  ///< exact (L1) penalty per (m/s)² of speed-limit violation
  double obstacle_slack = 1.0e4;  ///< exact (L1) penalty per m of keep-out violation

  /// The fields, once, in the order the reader reads them. `terminal`'s rule is >= 1, more
  /// than its field's > 0; MpcParams::validate() checks the rest, and the rule between
  /// `command_rate` and `tracking`.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"tracking", "1/m², 1/rad²", "Q on (q − η)², per channel (x, y, z, ψ)",
             FieldRule::NonNegative},
            self.tracking);
    v.field({"rate_tracking", "s²/m², s²/rad²", "V on (q̇ − η̇)²", FieldRule::NonNegative},
            self.rate_tracking);
    v.field({"command_rate", "s²/m², s²/rad²",
             "R on ((u_k − u_{k−1})/h)², per stage R/h²; > 0 where `tracking` is 0",
             FieldRule::NonNegative},
            self.command_rate);
    v.field(
        {"terminal", "", "w_N: multiplier of Q and V at stage N; at least 1", FieldRule::Positive},
        self.terminal);
    v.field({"speed_slack", "s²/m²", "ρ_v: exact (L1) penalty of a speed-limit violation",
             FieldRule::Positive},
            self.speed_slack);
    v.field({"obstacle_slack", "1/m", "ρ_o: exact (L1) penalty of a keep-out violation",
             FieldRule::Positive},
            self.obstacle_slack);
  }
};

/// Constraint bounds (docs/mpc.md, "Constraints"). The commanded acceleration of the inner
/// position loop is a = K3 (r̄ − r) − K4 ṙ (eq. 5 over m), evaluated at the start of each stage.
struct MpcConstraints {
  double max_tilt = 0.6;     ///< θ_max of ‖a_xy‖ ≤ (g + a_z) tan θ_max, rad, in (0, π/2)
  double min_thrust = 2.0;   ///< lower bound on the thrust's vertical part m (g + a_z), N
  double max_thrust = 25.0;  ///< upper bound on ‖f̄‖ = m ‖a + g e3‖, N
  double max_speed = 2.0;    ///< ‖ṙ‖ bound on the predicted states (soft), m/s
  double max_command_offset = 1.0;  ///< ‖r̄ − r‖ bound, m
  double obstacle_margin = 0.05;    ///< added to the scenario's vehicle radius + clearance, m
  bool ignore_boxes = false;        ///< boxes have no smooth keep-out; true skips them silently

  /// The fields, once, in the order the reader reads them. The rules beyond a FieldRule
  /// (max_tilt below 1.5, max_thrust above min_thrust and within the rotors) are
  /// MpcParams::validate()'s and the reader's.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"max_tilt", "rad", "θ_max of ‖a_xy‖ ≤ (g + a_z) tan θ_max; below 1.5",
             FieldRule::Positive},
            self.max_tilt);
    v.field({"min_thrust", "N", "lower bound on the thrust's vertical part m (g + a_z)",
             FieldRule::NonNegative},
            self.min_thrust);
    v.field({"max_thrust", "N",
             "upper bound on ‖f̄‖ = m ‖a + g e3‖; above `min_thrust`, at most the rotors' total",
             FieldRule::Positive},
            self.max_thrust);
    v.field({"max_speed", "m/s", "‖ṙ‖ bound on the predicted states (soft)", FieldRule::Positive},
            self.max_speed);
    v.field({"max_command_offset", "m", "‖r̄ − r‖ bound", FieldRule::Positive},
            self.max_command_offset);
    v.field(
        {"obstacle_margin", "m", "added to the scenario's `vehicle_radius` + `safety_clearance`",
         FieldRule::NonNegative},
        self.obstacle_margin);
    v.field({"ignore_boxes", "",
             "boxes have no smooth keep-out: true skips them, false makes one an error"},
            self.ignore_boxes);
  }
};

/// How Ipopt is run (docs/mpc.md, "Solver"). The iteration cap is the main limit, so that the
/// same configuration gives the same numbers on any machine; the CPU cap is a safety net.
struct MpcSolverOptions {
  /// Ipopt max_iter (≥ 0): the limit that binds. Warm solves need 1–9 iterations; the cold
  /// first solve of a constrained manoeuvre took 54 in the tilt test, hence the margin.
  int max_iterations = 100;
  /// Ipopt max_cpu_time per MPC step, s (> 0): a safety net, hits are counted. Generous by
  /// default because CPU time depends on machine load, and a cap that binds makes results
  /// depend on it; a real-time deployment sets it below the MPC step (docs/mpc.md).
  double max_cpu_time = 0.5;
  double tolerance = 1.0e-6;             ///< Ipopt tol
  double acceptable_tolerance = 1.0e-4;  ///< Ipopt acceptable_tol
  int acceptable_iterations = 5;         ///< Ipopt acceptable_iter
  bool warm_start = true;                ///< shifted previous primal-dual solution as the start
  /// Barrier parameter of warm starts (cold starts: 0.1). Measured on the paper flight at
  /// N = 20: 1e-3 → 3 iterations median, 1e-5 → 2, 1e-6 → 3, 1e-7 → 1 (same trajectory).
  double mu_init = 1.0e-7;
  double warm_start_push = 1.0e-6;  ///< warm_start_bound_push, _mult_bound_push, _slack_bound_push
  std::string mu_strategy = "monotone";  ///< "monotone" or "adaptive"
  int print_level = 0;                   ///< Ipopt print_level, 0..12
  std::string derivative_test = "none";  ///< "none", "first-order", "second-order"
  /// After this many failed solves in a row (≥ 0; 0: never) the MPC stops calling Ipopt at
  /// every step and retries after 1, 2, 4, … MPC steps, at most `max_retry_interval`, falling
  /// back in between; a success returns to solving every step. Bounds the work of a flight whose
  /// problem cannot be solved (an absurd model) without touching one whose solves succeed.
  int max_consecutive_failures = 5;
  int max_retry_interval = 64;  ///< MPC steps (≥ 1) between retries, at most
  std::string output_file;      ///< Ipopt output_file (empty: none), for the checker test
  int mumps_mem_percent = 10;   ///< MUMPS workspace over-allocation, %
  int mumps_pivot_order = 0;    ///< MUMPS ordering: 0 AMD, 2 AMF, 5 METIS, 7 automatic

  void validate() const;
};

/// Steady-state Kalman filter on each channel augmented with a constant input disturbance
/// (`ḋ = w`), fed the measured (q, q̇). Noise intensities, not gains: the filter's bandwidth
/// follows from their ratio.
struct ObserverParams {
  Eigen::Vector4d disturbance_noise{2.0, 2.0, 2.0, 4.0};  ///< σ of ḋ, m/√s (rad/√s)
  double position_noise = 2.0e-3;                         ///< σ of the measured q, m (rad)
  double velocity_noise = 1.0e-2;                         ///< σ of the measured q̇, m/s (rad/s)
  double model_noise = 1.0e-2;  ///< σ of the acceleration model error, m/s^1.5

  /// The fields, once, in the order the reader reads them.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"disturbance_noise", "m/√s (ψ: rad/√s)", "σ of ḋ, per channel (x, y, z, ψ)",
             FieldRule::NonNegative},
            self.disturbance_noise);
    v.field({"position_noise", "m (ψ: rad)", "σ of the measured q", FieldRule::Positive},
            self.position_noise);
    v.field({"velocity_noise", "m/s (ψ: rad/s)", "σ of the measured q̇", FieldRule::Positive},
            self.velocity_noise);
    v.field({"model_noise", "m/s^1.5", "σ of the acceleration model error", FieldRule::NonNegative},
            self.model_noise);
  }

  /// Throws std::invalid_argument naming the field ("mpc.observer.position_noise").
  void validate() const;
};

struct MpcParams {
  int horizon = 20;    ///< N, stages (≥ 1)
  double step = 0.05;  ///< h, s: a multiple of the guidance step; commands held in between
  MpcWeights weights;
  MpcConstraints constraints;
  MpcSolverOptions solver;
  bool disturbance_observer = false;  ///< true: the offset-free `mpc-do`
  /// Predict with the attitude loop's lag: the horizontal accelerations follow the commanded
  /// ones as a first-order response of time constant `attitude_time_constant` (docs/mpc.md).
  bool attitude_lag = false;
  /// τ of that response, s (> 0). 0.25 s is K2/K1 of the paper's attitude loop (15/60), the
  /// time constant of the first-order fit of ω̇ = −K1 α̃ − K2 ω.
  double attitude_time_constant = 0.25;
  ObserverParams observer;

  /// Its own numbers that a field list can say, once, in the order the reader reads them (the
  /// nested structs have lists of their own). The horizon, an integer of at most 500, and
  /// the solver's options are read and checked by hand.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"step", "s",
             "h: the MPC step, a whole multiple of `simulation.step`; commands held in between",
             FieldRule::Positive},
            self.step);
    v.field({"attitude_lag", "", "predict the attitude loop's first-order lag on x and y"},
            self.attitude_lag);
    v.field({"attitude_time_constant", "s", "τ of that lag (K2/K1 of the paper's attitude loop)",
             FieldRule::Positive},
            self.attitude_time_constant);
  }

  /// Throws std::invalid_argument naming the field ("mpc.weights.terminal") and the value.
  void validate() const;

  /// The defaults of `mpc-do`: the observer on, and a position command-rate weight of 1 s²/m²
  /// instead of 0.25 (400 per m² per stage at h = 0.05 s instead of 100). The observer adds a loop through the unmodelled attitude lag; with the
  /// plain MPC's weight that loop oscillates (docs/mpc.md, "Tuning").
  static MpcParams offset_free();
};

}  // namespace wayguide::mpc
