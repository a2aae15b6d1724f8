#include "ipopt_solver.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <IpUtils.hpp>
#include <chrono>
#include <mutex>
#include <stdexcept>

namespace wayguide::mpc::detail {
namespace {

using Ipopt::Index;
using Ipopt::Number;

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown";
}

/// The TNLP view of an MpcProblem; one instance per solve keeps the start and the result apart.
class MpcTnlp final : public Ipopt::TNLP {
 public:
  explicit MpcTnlp(const MpcProblem& problem) : p_(problem) {}

  /// Points the next solve at its start and its result.
  void bind(const PrimalDual& start, PrimalDual& solution) {
    start_ = &start;
    solution_ = &solution;
  }
  const MpcProblem& problem() const { return p_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = p_.num_variables();
    m = p_.num_constraints();
    nnz_jac_g = p_.jacobian_nonzeros();
    nnz_h_lag = p_.hessian_nonzeros();
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index /*n*/, Number* x_l, Number* x_u, Index /*m*/, Number* g_l,
                       Number* g_u) override {
    p_.variable_bounds(x_l, x_u);
    p_.constraint_bounds(g_l, g_u);
    return true;
  }

  bool get_constraints_linearity(Index m, LinearityType* types) override {
    // Dynamics and the vertical-thrust rows are linear; Ipopt then skips their Hessians.
    const int R = p_.rows_per_stage();
    const int nx = p_.state_size();
    for (Index i = 0; i < m; ++i) {
      const int r = i % R;
      types[i] = (r < nx || r == nx + 2) ? LINEAR : NON_LINEAR;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                          Index m, bool init_lambda, Number* lambda) override {
    if (init_x)
      for (Index i = 0; i < n; ++i) x[i] = start_->z[i];
    if (init_z) {
      if (!start_->has_multipliers) return false;
      for (Index i = 0; i < n; ++i) {
        z_L[i] = start_->z_lower[i];
        z_U[i] = start_->z_upper[i];
      }
    }
    if (init_lambda) {
      if (!start_->has_multipliers) return false;
      for (Index i = 0; i < m; ++i) lambda[i] = start_->lambda[i];
    }
    return true;
  }

  bool eval_f(Index /*n*/, const Number* x, bool /*new_x*/, Number& obj) override {
    obj = p_.objective(x);
    return true;
  }
  bool eval_grad_f(Index /*n*/, const Number* x, bool /*new_x*/, Number* grad) override {
    p_.gradient(x, grad);
    return true;
  }
  bool eval_g(Index /*n*/, const Number* x, bool /*new_x*/, Index /*m*/, Number* g) override {
    p_.constraints(x, g);
    return true;
  }
  bool eval_jac_g(Index /*n*/, const Number* x, bool /*new_x*/, Index /*m*/, Index nele,
                  Index* iRow, Index* jCol, Number* values) override {
    if (values == nullptr) {
      for (Index e = 0; e < nele; ++e) {
        iRow[e] = p_.jacobian_rows()[e];
        jCol[e] = p_.jacobian_cols()[e];
      }
    } else {
      p_.jacobian(x, values);
    }
    return true;
  }
  bool eval_h(Index /*n*/, const Number* x, bool /*new_x*/, Number obj_factor, Index /*m*/,
              const Number* lambda, bool /*new_lambda*/, Index nele, Index* iRow, Index* jCol,
              Number* values) override {
    if (values == nullptr) {
      for (Index e = 0; e < nele; ++e) {
        iRow[e] = p_.hessian_rows()[e];
        jCol[e] = p_.hessian_cols()[e];
      }
    } else {
      p_.hessian(x, obj_factor, lambda, values);
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn /*status*/, Index n, const Number* x,
                         const Number* z_L, const Number* z_U, Index m, const Number* /*g*/,
                         const Number* lambda, Number /*obj_value*/,
                         const Ipopt::IpoptData* /*ip_data*/,
                         Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    solution_->z = Eigen::Map<const Eigen::VectorXd>(x, n);
    solution_->z_lower = Eigen::Map<const Eigen::VectorXd>(z_L, n);
    solution_->z_upper = Eigen::Map<const Eigen::VectorXd>(z_U, n);
    solution_->lambda = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    solution_->has_multipliers = true;
  }

 private:
  const MpcProblem& p_;
  const PrimalDual* start_ = nullptr;
  PrimalDual* solution_ = nullptr;
};

}  // namespace

struct IpoptSolver::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  MpcSolverOptions options;
  // One TNLP for the solver's life: ReOptimizeTNLP then reuses Ipopt's algorithm objects and,
  // with warm_start_same_structure, MUMPS's symbolic analysis, which dominate small solves.
  Ipopt::SmartPtr<MpcTnlp> tnlp;
  double cpu_origin = 0.0;  ///< Ipopt::CpuTime() at the first OptimizeTNLP

  void set(const std::string& key, const std::string& value) {
    if (!app->Options()->SetStringValue(key, value))
      throw std::runtime_error("Ipopt rejected option " + key + " = " + value);
  }
  void set(const std::string& key, double value) {
    if (!app->Options()->SetNumericValue(key, value))
      throw std::runtime_error("Ipopt rejected option " + key + " = " + std::to_string(value));
  }
  void set(const std::string& key, int value) {
    if (!app->Options()->SetIntegerValue(key, value))
      throw std::runtime_error("Ipopt rejected option " + key + " = " + std::to_string(value));
  }
};

namespace {

// Debian's MUMPS (libdmumps_seq) keeps global state and is not thread-safe: two solves at once
// from a campaign's thread pool abort in DMUMPS_LOAD_INIT. Every call into Ipopt (and so into
// MUMPS) holds this lock; the rest of a flight still runs in parallel.
std::mutex& ipopt_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

IpoptSolver::IpoptSolver(const MpcSolverOptions& options) : impl_(std::make_unique<Impl>()) {
  options.validate();
  const std::lock_guard<std::mutex> lock(ipopt_mutex());
  impl_->options = options;
  // Ipopt 3.11 has no IpoptApplicationFactory; the console journal is created here and kept
  // quiet through print_level.
  impl_->app = new Ipopt::IpoptApplication();
  Impl& s = *impl_;
  s.set("print_level", options.print_level);
  s.set("sb", std::string("yes"));  // no banner
  s.set("tol", options.tolerance);
  s.set("acceptable_tol", options.acceptable_tolerance);
  s.set("acceptable_iter", options.acceptable_iterations);
  s.set("max_iter", options.max_iterations);
  s.set("max_cpu_time", options.max_cpu_time);
  s.set("mu_strategy", options.mu_strategy);
  s.set("jac_c_constant", std::string("yes"));  // the dynamics are linear
  s.set("linear_solver", std::string("mumps"));
  // MUMPS's default 1000 % workspace over-allocation costs page faults on every factorisation of
  // this small KKT system; Ipopt grows the workspace itself if a factorisation needs more.
  s.set("mumps_mem_percent", options.mumps_mem_percent);
  s.set("mumps_pivot_order", options.mumps_pivot_order);
  s.set("warm_start_bound_push", options.warm_start_push);
  s.set("warm_start_mult_bound_push", options.warm_start_push);
  s.set("warm_start_slack_bound_push", options.warm_start_push);
  s.set("warm_start_bound_frac", options.warm_start_push);
  s.set("warm_start_slack_bound_frac", options.warm_start_push);
  if (options.derivative_test != "none") {
    s.set("derivative_test", options.derivative_test);
  }
  if (!options.output_file.empty()) {
    s.set("output_file", options.output_file);
    s.set("file_print_level", 5);
  }
  if (s.app->Initialize() != Ipopt::Solve_Succeeded)
    throw std::runtime_error("Ipopt failed to initialise");
}

IpoptSolver::~IpoptSolver() {
  const std::lock_guard<std::mutex> lock(ipopt_mutex());
  impl_.reset();
}

SolveOutcome IpoptSolver::solve(const MpcProblem& problem, const PrimalDual& start,
                                PrimalDual& solution, double cpu_budget) {
  const std::lock_guard<std::mutex> lock(ipopt_mutex());
  Impl& s = *impl_;
  const bool warm = s.options.warm_start && start.has_multipliers;
  s.set("warm_start_init_point", std::string(warm ? "yes" : "no"));
  s.set("mu_init", warm ? s.options.mu_init : 0.1);

  const bool reuse = Ipopt::IsValid(s.tnlp) && &s.tnlp->problem() == &problem;
  if (!reuse) s.tnlp = new MpcTnlp(problem);
  s.tnlp->bind(start, solution);
  s.set("warm_start_same_structure", std::string(reuse ? "yes" : "no"));
  // Ipopt 3.11 measures max_cpu_time from the first OptimizeTNLP, not from each ReOptimizeTNLP,
  // so the cap is moved along by the CPU time used since.
  if (!reuse) s.cpu_origin = Ipopt::CpuTime();
  const double cap = cpu_budget > 0.0 ? cpu_budget : s.options.max_cpu_time;
  s.set("max_cpu_time", (reuse ? Ipopt::CpuTime() - s.cpu_origin : 0.0) + cap);
  solution.has_multipliers = false;
  const double cpu_start = Ipopt::CpuTime();
  const auto t0 = std::chrono::steady_clock::now();
  const Ipopt::ApplicationReturnStatus status =
      reuse ? s.app->ReOptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(s.tnlp)))
            : s.app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(s.tnlp)));
  const auto t1 = std::chrono::steady_clock::now();

  SolveOutcome out;
  out.status = static_cast<int>(status);
  out.status_name = status_name(status);
  out.success = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  out.cpu_cap_hit = status == Ipopt::Maximum_CpuTime_Exceeded;
  out.iteration_cap_hit = status == Ipopt::Maximum_Iterations_Exceeded;
  out.solve_time_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  out.cpu_time_s = Ipopt::CpuTime() - cpu_start;
  if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = s.app->Statistics(); Ipopt::IsValid(stats))
    out.iterations = stats->IterationCount();
  if (out.success && !solution.has_multipliers) out.success = false;
  if (out.success && !solution.z.allFinite()) {
    out.success = false;
    out.status_name = "NonFinite_Solution";
  }
  return out;
}

}  // namespace wayguide::mpc::detail
