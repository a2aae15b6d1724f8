#include <cmath>
#include <sstream>
#include <stdexcept>

#include "wayguide/mpc/mpc_params.hpp"

namespace wayguide::mpc {
namespace {

[[noreturn]] void fail(const std::string& field, const std::string& rule, double value) {
  std::ostringstream msg;
  msg << field << " must be " << rule << ", got " << value;
  throw std::invalid_argument(msg.str());
}
void positive(const std::string& field, double v) {
  if (!(std::isfinite(v) && v > 0.0)) fail(field, "> 0", v);
}

}  // namespace

void MpcSolverOptions::validate() const {
  if (max_iterations < 0) fail("mpc.solver.max_iterations", ">= 0", max_iterations);
  positive("mpc.solver.max_cpu_time", max_cpu_time);
  positive("mpc.solver.tolerance", tolerance);
  positive("mpc.solver.acceptable_tolerance", acceptable_tolerance);
  if (acceptable_iterations < 0)
    fail("mpc.solver.acceptable_iterations", ">= 0", acceptable_iterations);
  positive("mpc.solver.mu_init", mu_init);
  positive("mpc.solver.warm_start_push", warm_start_push);
  if (warm_start_push >= 0.5) fail("mpc.solver.warm_start_push", "< 0.5", warm_start_push);
  if (mu_strategy != "monotone" && mu_strategy != "adaptive")
    throw std::invalid_argument("mpc.solver.mu_strategy must be monotone or adaptive, got " +
                                mu_strategy);
  if (print_level < 0 || print_level > 12) fail("mpc.solver.print_level", "in 0..12", print_level);
  if (mumps_mem_percent < 0) fail("mpc.solver.mumps_mem_percent", ">= 0", mumps_mem_percent);
  if (mumps_pivot_order < 0 || mumps_pivot_order > 7)
    fail("mpc.solver.mumps_pivot_order", "in 0..7", mumps_pivot_order);
  if (max_consecutive_failures < 0)
    fail("mpc.solver.max_consecutive_failures", ">= 0", max_consecutive_failures);
  if (max_retry_interval < 1) fail("mpc.solver.max_retry_interval", ">= 1", max_retry_interval);
  if (derivative_test != "none" && derivative_test != "first-order" &&
      derivative_test != "second-order")
    throw std::invalid_argument(
        "mpc.solver.derivative_test must be none, first-order or second-order, got " +
        derivative_test);
}

void ObserverParams::validate() const { validate_fields(*this, "mpc.observer"); }

void MpcParams::validate() const {
  if (horizon < 1) fail("mpc.horizon", ">= 1", horizon);
  if (horizon > 500) fail("mpc.horizon", "<= 500", horizon);
  validate_fields(*this, "mpc");  // step, attitude_time_constant
  // terminal's rule, >= 1, narrows its field's (> 0): checked first, so that a bad value is
  // told the whole rule.
  if (!(std::isfinite(weights.terminal) && weights.terminal >= 1.0))
    fail("mpc.weights.terminal", ">= 1", weights.terminal);
  validate_fields(weights, "mpc.weights");
  for (int c = 0; c < 4; ++c) {
    // A zero command-rate and zero tracking weight leaves that channel's commands undetermined.
    if (weights.command_rate[c] <= 0.0 && weights.tracking[c] <= 0.0)
      fail("mpc.weights.command_rate[" + std::to_string(c) + "]", "> 0 where tracking is 0",
           weights.command_rate[c]);
  }
  // max_tilt's rule, in (0, 1.5), narrows its field's (> 0): checked first too.
  const MpcConstraints& c = constraints;
  if (!(std::isfinite(c.max_tilt) && c.max_tilt > 0.0 && c.max_tilt < 1.5))
    fail("mpc.constraints.max_tilt", "in (0, 1.5) rad", c.max_tilt);
  validate_fields(c, "mpc.constraints");
  if (c.max_thrust <= c.min_thrust)
    fail("mpc.constraints.max_thrust", "> min_thrust (" + std::to_string(c.min_thrust) + ")",
         c.max_thrust);
  solver.validate();
  observer.validate();
}

MpcParams MpcParams::offset_free() {
  MpcParams p;
  p.disturbance_observer = true;
  p.weights.command_rate.head<3>().setConstant(1.0);
  return p;
}

}  // namespace wayguide::mpc
