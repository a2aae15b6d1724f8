#pragma once
/// @file
/// Model predictive guidance (docs/mpc.md): every MPC step h it solves the nonlinear program of
/// problem.hpp with Ipopt from the measured state and outputs the first command (r̄, ψ̄), held
/// until the next solve. The offset-free variant (`mpc-do`) adds the input-disturbance estimate
/// of an InputDisturbanceObserver to the prediction.
///
/// In: the measured (r, ṙ, ψ, ψ̇), η at t, and the mission (waypoints, active index, the
/// reference filter, which is copied and stepped over the horizon, switching to the next
/// waypoint where the plan reaches the active one). Out: r̄ (m, ground) and ψ̄ (rad).
/// Faults: a solve that does not converge (or hits the CPU cap) is counted and its Ipopt status
/// recorded; the guidance then follows the previous plan, shifted, and once that runs out the
/// reference itself (r̄ = η_{1:3}, ψ̄ = η4). After `solver.max_consecutive_failures` failures
/// in a row it retries at growing intervals and falls back in between (status
/// "Skipped_After_Failures"). It never outputs a non-finite command.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "wayguide/guidance/guidance.hpp"
#include "wayguide/guidance/reduced_model.hpp"
#include "wayguide/mpc/disturbance_observer.hpp"
#include "wayguide/mpc/mpc_params.hpp"
#include "wayguide/mpc/prediction_model.hpp"
#include "wayguide/mpc/problem.hpp"
#include "wayguide/sim/environment.hpp"

namespace wayguide::mpc {

namespace detail {
class IpoptSolver;
struct PrimalDual;
}  // namespace detail

/// What the MPC knows of the vehicle besides its reduced-model gains.
struct MpcVehicle {
  double mass = 1.0;            ///< kg
  double gravity = 9.81;        ///< m/s²
  double guidance_step = 0.01;  ///< T, s: the interval between update() calls
};

/// One Ipopt call.
struct SolveRecord {
  double t = 0.0;      ///< s
  std::string status;  ///< Ipopt's return status, e.g. "Solve_Succeeded"
  int iterations = 0;
  double solve_time_ms = 0.0;  ///< wall time
  double cpu_time_ms = 0.0;    ///< process CPU time (what Ipopt's max_cpu_time counts)
  bool fallback = false;       ///< the command did not come from this solve
  bool retried = false;      ///< a failed warm start was retried cold (times and iterations summed)
  std::string first_status;  ///< the warm attempt's status when retried
  bool skipped = false;      ///< no Ipopt call: paused after too many failures in a row
};

/// The keep-out regions the MPC derives from an environment: spheres and vertical cylinders,
/// inflated by the vehicle radius, the scenario's clearance and `constraints.obstacle_margin`.
/// Throws std::invalid_argument for a box unless `constraints.ignore_boxes`.
std::vector<KeepOut> keep_outs_from(const Environment& environment,
                                    const MpcConstraints& constraints);

class MpcGuidance final : public Guidance {
 public:
  /// The name of the plain MPC, and of the offset-free one (register.cpp registers both).
  static constexpr const char* kName = "mpc";
  static constexpr const char* kOffsetFreeName = "mpc-do";

  /// Throws std::invalid_argument for bad parameters, an MPC step that is not a multiple of the
  /// guidance step, or an obstacle the MPC cannot represent.
  MpcGuidance(const MpcParams& params, const ReducedModelGains& model, const MpcVehicle& vehicle,
              const Environment& environment, std::string name = kName);
  ~MpcGuidance() override;

  void reset(const GuidanceInput& initial) override;
  GuidanceCommand update(const GuidanceInput& input) override;
  std::string name() const override { return name_; }

  /// solve_time_ms.{median,p95,p99,max}, iterations_median, fallbacks, solves (Ipopt calls),
  /// skipped_solves, cpu_cap_hits,
  /// iteration_cap_hits, cold_retries and failed_status.<Ipopt status> counts.
  std::vector<std::pair<std::string, double>> statistics() const override;
  /// Decisions: MPC steps so far (solved or skipped); fallbacks: those whose command did not
  /// come from their own solve.
  GuidanceHealth health() const override;

  const MpcParams& params() const { return params_; }
  const MpcProblem& problem() const { return *problem_; }
  const std::vector<SolveRecord>& solve_log() const { return log_; }
  std::size_t fallbacks() const { return fallbacks_; }
  /// d̂ (zero without the observer), input-referred: m, m, m, rad.
  Eigen::Vector4d disturbance_estimate() const;
  /// Predicted states x_1..x_N of the plan the current command comes from (empty before any
  /// successful solve).
  std::vector<State8> predicted_states() const;

 private:
  void solve(const GuidanceInput& input);
  void predict_reference(const GuidanceInput& input, ProblemData& data,
                         std::vector<Eigen::Vector4d>& eta_ddot) const;
  void shift_into(int shift, detail::PrimalDual& start) const;
  void push_out_of_keep_outs(const ProblemData& data, Eigen::VectorXd& z) const;
  GuidanceCommand reference_command(const GuidanceInput& input) const;
  /// The command of a step without a fresh solution: the previous plan, else the reference.
  void fall_back(const GuidanceInput& input);

  MpcParams params_;
  ReducedModelGains gains_;
  MpcVehicle vehicle_;
  std::string name_;
  DiscreteReducedModel model_;
  std::unique_ptr<MpcProblem> problem_;
  std::unique_ptr<detail::IpoptSolver> solver_;
  std::unique_ptr<InputDisturbanceObserver> observer_;
  int steps_per_solve_ = 1;

  // Per-run state (cleared by reset()).
  long long calls_ = 0;
  std::unique_ptr<detail::PrimalDual> plan_;  ///< last successful solution
  bool have_plan_ = false;
  int plan_age_ = 0;                                   ///< MPC steps since plan_ was computed
  Eigen::Vector4d command_ = Eigen::Vector4d::Zero();  ///< held command (heading unwrapped)
  std::vector<SolveRecord> log_;
  std::size_t fallbacks_ = 0;
  int consecutive_failures_ = 0;  ///< failed solves in a row
  int skips_left_ = 0;            ///< MPC steps to skip before the next retry
  int retry_interval_ = 1;        ///< the next pause, MPC steps (doubles up to the cap)
  /// The attitude lag's state: (a_x, a_y) now, and the commanded acceleration held since the
  /// last call, m/s². Zero at hover.
  Eigen::Vector2d lag_acceleration_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d lag_drive_ = Eigen::Vector2d::Zero();
  double lag_decay_ = 0.0;  ///< exp(−T/τ)
};

}  // namespace wayguide::mpc
