#pragma once
/// @file
/// The MPC's nonlinear program, written once with exact, sparse first and second derivatives
/// and no dependence on the solver (the Ipopt adapter lives in src/). docs/mpc.md has the
/// equations; in short, with stages k = 0..N−1, commands u_k, predicted states x_{k+1}:
///
///   min  Σ_{k=1..N} w_k [‖q_k − η_k‖²_Q + ‖q̇_k − η̇_k‖²_V] + Σ_{k=0..N−1} ‖(u_k − u_{k−1})/h‖²_R
///        + ρ_v Σ s^v_k + ρ_o Σ s^o_{k,j}
///   s.t. x_{k+1} = A x_k + B (u_k + d̂)                         (ZOH of eqs 6–7, linear)
///        a_k = K3 (u_{k,1:3} − r_k) − K4 ṙ_k                     (commanded acceleration, eq. 5)
///        √(‖a_{k,xy}‖² + ε²) − tan θ_max (g + a_{k,z}) ≤ 0        (tilt; ε = 0.01 m/s²)
///        ‖a_k + g e3‖² ≤ (T_max/m)²,  a_{k,z} ≥ T_min/m − g        (thrust range)
///        ‖u_{k,1:3} − r_k‖² ≤ d_max²                               (command offset)
///        ‖ṙ_{k+1}‖² − s^v_k ≤ v_max²,  s^v_k ≥ 0                    (speed, soft)
///        dist_j(r_{k+1}) + s^o_{k,j} ≥ R_j,  s^o ≥ 0               (keep-out, soft)
///
/// with w_k = 1 and w_N = `terminal`; R is a weight on the command's rate (per second), applied
/// per stage as R/h/h on the squared step. Variables are ordered stage by stage,
/// [u_k (4), x_{k+1} (8, or 10 with the attitude lag), s^v_k, s^o_{k,1..J}], which keeps the
/// KKT matrix banded.

#include <Eigen/Core>
#include <map>
#include <utility>
#include <vector>

#include "wayguide/math/rotation.hpp"
#include "wayguide/mpc/mpc_params.hpp"
#include "wayguide/mpc/prediction_model.hpp"

namespace wayguide::mpc {

/// A keep-out region for the MPC: a sphere, or a vertical cylinder treated as unbounded in z
/// (conservative: the MPC never flies over a cylinder). `radius` is already inflated by the
/// vehicle radius, the scenario's clearance and the MPC's margin.
struct KeepOut {
  enum class Kind { Sphere, Cylinder };
  Kind kind = Kind::Sphere;
  Vector3 center = Vector3::Zero();  ///< m (z unused for cylinders)
  double radius = 0.0;               ///< m
  /// Distance from `p` to the centre (sphere) or the axis (cylinder), m.
  double centre_distance(const Vector3& p) const;
};

/// What changes from one solve to the next.
struct ProblemData {
  State8 x0 = State8::Zero();  ///< measured state, heading unwrapped
  Eigen::Vector4d previous_command = Eigen::Vector4d::Zero();  ///< u_{−1}
  Eigen::Vector4d disturbance = Eigen::Vector4d::Zero();       ///< d̂, input-referred
  std::vector<Eigen::Vector4d> eta;                            ///< η at stages 1..N
  std::vector<Eigen::Vector4d> eta_dot;                        ///< η̇ at stages 1..N
  /// (a_x, a_y) at stage 0, m/s²: the lagged acceleration, for a model with the attitude lag.
  Eigen::Vector2d lag0 = Eigen::Vector2d::Zero();
};

class MpcProblem {
 public:
  /// Throws std::invalid_argument for a horizon < 1 or a model with another step count.
  MpcProblem(int horizon, const DiscreteReducedModel& model, const ReducedModelGains& gains,
             const MpcWeights& weights, const MpcConstraints& constraints, double mass,
             double gravity, std::vector<KeepOut> keep_outs);

  int horizon() const { return N_; }
  int num_variables() const { return n_; }
  int num_constraints() const { return m_; }
  int jacobian_nonzeros() const { return static_cast<int>(jac_rows_.size()); }
  int hessian_nonzeros() const { return static_cast<int>(hess_rows_.size()); }
  const std::vector<KeepOut>& keep_outs() const { return keep_outs_; }

  /// Variable layout.
  int stage_size() const { return S_; }
  int state_size() const { return nx_; }                     ///< 8, or 10 with the attitude lag
  int command_index(int k) const { return k * S_; }          ///< u_k, k = 0..N−1
  int state_index(int k) const { return (k - 1) * S_ + 4; }  ///< x_k, k = 1..N
  int speed_slack_index(int k) const { return k * S_ + 4 + nx_; }  ///< s^v_k (on x_{k+1})
  int obstacle_slack_index(int k, int j) const { return k * S_ + 5 + nx_ + j; }
  /// Rows of stage k begin at `k * rows_per_stage()`: `state_size()` dynamics, tilt, thrust,
  /// vertical thrust, offset, speed, then one per keep-out.
  int rows_per_stage() const { return R_; }
  /// The command-rate weight per stage, R/h/h, on (u_k − u_{k−1})².
  const Eigen::Vector4d& command_rate_per_stage() const { return rate_; }

  void set_data(const ProblemData& data);
  const ProblemData& data() const { return data_; }

  void variable_bounds(double* lower, double* upper) const;
  void constraint_bounds(double* lower, double* upper) const;
  const std::vector<int>& jacobian_rows() const { return jac_rows_; }
  const std::vector<int>& jacobian_cols() const { return jac_cols_; }
  const std::vector<int>& hessian_rows() const { return hess_rows_; }  ///< lower triangle
  const std::vector<int>& hessian_cols() const { return hess_cols_; }

  double objective(const double* z) const;
  void gradient(const double* z, double* grad) const;
  void constraints(const double* z, double* g) const;
  void jacobian(const double* z, double* values) const;
  /// obj_factor ∇²f + Σ λ_i ∇²g_i, lower triangle in the order of hessian_rows().
  void hessian(const double* z, double obj_factor, const double* lambda, double* values) const;

  /// A primal point from commands alone: states by propagating the model from x0, slacks at the
  /// smallest value that satisfies their rows. `commands` has N entries.
  Eigen::VectorXd primal_from_commands(const std::vector<Eigen::Vector4d>& commands) const;
  /// Commanded acceleration a_k = K3 (u − r) − K4 ṙ of stage k at the point z, m/s².
  Vector3 commanded_acceleration(const double* z, int k) const;
  State8 state(const double* z, int k) const;  ///< x_k (k = 0 gives x0)
  Eigen::Vector4d command(const double* z, int k) const;

 private:
  enum class RowType { Tilt, Thrust, VerticalThrust, Offset, Speed, KeepOut };
  struct Row {
    RowType type;
    int stage;
    int keep_out;
    int index;                ///< global row index
    std::vector<int> locals;  ///< global variable per local slot (−1: a parameter)
    int jac_begin;            ///< first Jacobian entry of this row
    std::vector<std::pair<int, int>> hess_pairs;  ///< local (a, b) with an entry
    std::vector<int> hess_pos;                    ///< its position in the Hessian values
  };
  /// Value of row `r` at local values `w`; gradient and Hessian (L×L, row-major) if asked.
  double evaluate(const Row& r, const double* w, double* grad, double* hess) const;
  void gather(const Row& r, const double* z, double* w) const;
  int add_hessian_entry(int i, int j);

  int N_, nx_, S_, R_, n_, m_;
  DiscreteReducedModel model_;
  Eigen::Vector3d K3_, K4_;
  Eigen::Vector4d rate_;  ///< command-rate weight per stage
  MpcWeights weights_;
  MpcConstraints constraints_;
  double mass_, gravity_, tan_tilt_;
  std::vector<KeepOut> keep_outs_;
  ProblemData data_;

  std::vector<Row> rows_;  ///< inequality rows
  std::vector<int> jac_rows_, jac_cols_;
  std::vector<double> jac_constant_;  ///< values of the dynamics rows' entries
  int dynamics_jac_entries_ = 0;
  std::vector<int> hess_rows_, hess_cols_;
  std::vector<std::pair<int, double>> objective_hessian_;  ///< (position, value)
  std::map<std::pair<int, int>, int> hess_index_;          ///< (row, col) → position
};

}  // namespace wayguide::mpc
