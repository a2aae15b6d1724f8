#pragma once
// Private to wayguide_mpc: the only place that includes Ipopt headers, so that Ipopt's
// include paths and defines never leak into the public API.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "wayguide/mpc/mpc_params.hpp"
#include "wayguide/mpc/problem.hpp"

namespace wayguide::mpc::detail {

/// A primal-dual point in the layout of MpcProblem.
struct PrimalDual {
  Eigen::VectorXd z;        ///< primal
  Eigen::VectorXd z_lower;  ///< bound multipliers
  Eigen::VectorXd z_upper;
  Eigen::VectorXd lambda;  ///< constraint multipliers
  bool has_multipliers = false;
};

struct SolveOutcome {
  bool success = false;
  int status = 0;           ///< Ipopt::ApplicationReturnStatus
  std::string status_name;  ///< e.g. "Maximum_CpuTime_Exceeded"
  int iterations = 0;
  double solve_time_ms = 0.0;  ///< wall time of the Ipopt call
  double cpu_time_s = 0.0;     ///< process CPU time of the Ipopt call
  bool cpu_cap_hit = false;
  bool iteration_cap_hit = false;
};

class IpoptSolver {
 public:
  explicit IpoptSolver(const MpcSolverOptions& options);
  ~IpoptSolver();
  IpoptSolver(const IpoptSolver&) = delete;
  IpoptSolver& operator=(const IpoptSolver&) = delete;

  /// Solves `problem` from `start` within `cpu_budget` s of CPU time (≤ 0: the options' cap);
  /// on return `solution` holds Ipopt's final iterate (whatever the status). Never throws for a
  /// failed solve; throws std::runtime_error for a bad option.
  SolveOutcome solve(const MpcProblem& problem, const PrimalDual& start, PrimalDual& solution,
                     double cpu_budget = 0.0);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wayguide::mpc::detail
