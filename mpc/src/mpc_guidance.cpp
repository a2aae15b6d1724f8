#include "wayguide/mpc/mpc_guidance.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "ipopt_solver.hpp"

namespace wayguide::mpc {
namespace {

/// Linear-interpolation quantile of sorted values (q in [0, 1]).
double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

std::vector<KeepOut> keep_outs_from(const Environment& environment,
                                    const MpcConstraints& constraints) {
  const double inflate =
      environment.vehicle_radius + environment.safety_clearance + constraints.obstacle_margin;
  std::vector<KeepOut> out;
  for (std::size_t i = 0; i < environment.obstacles.size(); ++i) {
    const Obstacle& o = environment.obstacles[i];
    if (const auto* s = std::get_if<SphereObstacle>(&o)) {
      out.push_back({KeepOut::Kind::Sphere, s->center, s->radius + inflate});
    } else if (const auto* c = std::get_if<CylinderObstacle>(&o)) {
      out.push_back({KeepOut::Kind::Cylinder, Vector3(c->center_xy.x(), c->center_xy.y(), 0.0),
                     c->radius + inflate});
    } else if (!constraints.ignore_boxes) {
      std::ostringstream msg;
      msg << "obstacle " << i
          << " is a box, which the MPC has no smooth keep-out constraint for; use spheres or "
             "cylinders, or set mpc.constraints.ignore_boxes: true";
      throw std::invalid_argument(msg.str());
    }
  }
  return out;
}

MpcGuidance::MpcGuidance(const MpcParams& params, const ReducedModelGains& model,
                         const MpcVehicle& vehicle, const Environment& environment,
                         std::string name)
    : params_(params), gains_(model), vehicle_(vehicle), name_(std::move(name)) {
  params_.validate();
  gains_.validate();
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(vehicle_.mass) || !positive(vehicle_.gravity) ||
      !positive(vehicle_.guidance_step)) {
    std::ostringstream msg;
    msg << "mpc: vehicle mass, gravity and guidance step must be > 0, got " << vehicle_.mass << ", "
        << vehicle_.gravity << ", " << vehicle_.guidance_step;
    throw std::invalid_argument(msg.str());
  }
  const double ratio = params_.step / vehicle_.guidance_step;
  steps_per_solve_ = static_cast<int>(std::llround(ratio));
  if (steps_per_solve_ < 1 || std::abs(ratio - steps_per_solve_) > 1.0e-6 * ratio) {
    std::ostringstream msg;
    msg << "mpc.step must be a whole multiple of the guidance step " << vehicle_.guidance_step
        << " s, got " << params_.step << " s";
    throw std::invalid_argument(msg.str());
  }
  const double hover = vehicle_.mass * vehicle_.gravity;
  if (!(params_.constraints.min_thrust < hover && hover < params_.constraints.max_thrust)) {
    std::ostringstream msg;
    msg << "mpc.constraints: the hover thrust " << hover << " N must lie strictly inside "
        << "[min_thrust, max_thrust] = [" << params_.constraints.min_thrust << ", "
        << params_.constraints.max_thrust << "] N";
    throw std::invalid_argument(msg.str());
  }
  environment.validate();
  model_ = params_.attitude_lag ? DiscreteReducedModel::zero_order_hold_with_lag(
                                      gains_, params_.step, params_.attitude_time_constant)
                                : DiscreteReducedModel::zero_order_hold(gains_, params_.step);
  lag_decay_ = std::exp(-vehicle_.guidance_step / params_.attitude_time_constant);
  problem_ = std::make_unique<MpcProblem>(params_.horizon, model_, gains_, params_.weights,
                                          params_.constraints, vehicle_.mass, vehicle_.gravity,
                                          keep_outs_from(environment, params_.constraints));
  solver_ = std::make_unique<detail::IpoptSolver>(params_.solver);
  if (params_.disturbance_observer)
    observer_ = std::make_unique<InputDisturbanceObserver>(gains_, params_.observer,
                                                           vehicle_.guidance_step);
  plan_ = std::make_unique<detail::PrimalDual>();
}

MpcGuidance::~MpcGuidance() = default;

namespace {

void measured(const GuidanceInput& in, Eigen::Vector4d& q, Eigen::Vector4d& q_dot) {
  // The heading is unwrapped to the branch of η4, which is continuous over the flight.
  const double eta4 = in.reference.eta[kChannelHeading];
  q << in.r_g, eta4 + wrap_angle(in.heading - eta4);
  q_dot << in.v_g, in.heading_rate;
}

}  // namespace

void MpcGuidance::reset(const GuidanceInput& initial) {
  // A fresh Ipopt application per flight, so that a flight never depends on the one before.
  solver_ = std::make_unique<detail::IpoptSolver>(params_.solver);
  calls_ = 0;
  *plan_ = detail::PrimalDual{};
  have_plan_ = false;
  plan_age_ = 0;
  log_.clear();
  fallbacks_ = 0;
  consecutive_failures_ = 0;
  skips_left_ = 0;
  retry_interval_ = 1;
  lag_acceleration_.setZero();
  lag_drive_.setZero();
  Eigen::Vector4d q, q_dot;
  measured(initial, q, q_dot);
  command_ = q;  // "stay here": the previous command of the first solve
  if (observer_) observer_->reset(q, q_dot);
}

GuidanceCommand MpcGuidance::update(const GuidanceInput& input) {
  if (observer_ && calls_ > 0) {
    Eigen::Vector4d q, q_dot;
    measured(input, q, q_dot);
    observer_->update(command_, q, q_dot);
  }
  if (params_.attitude_lag && calls_ > 0) {
    // The inner loop's first-order response to the acceleration commanded over the last step.
    lag_acceleration_ = lag_decay_ * lag_acceleration_ + (1.0 - lag_decay_) * lag_drive_;
  }
  if (calls_ % steps_per_solve_ == 0) {
    if (skips_left_ > 0) {
      // Too many failures in a row: no Ipopt call this MPC step.
      --skips_left_;
      SolveRecord record;
      record.t = input.t;
      record.status = "Skipped_After_Failures";
      record.fallback = true;
      record.skipped = true;
      ++fallbacks_;
      fall_back(input);
      log_.push_back(std::move(record));
    } else {
      solve(input);
    }
  }
  ++calls_;
  if (!command_.allFinite()) {
    // Never reached with a finite state and reference; the guard keeps the promise regardless.
    const GuidanceCommand ref = reference_command(input);
    command_ << ref.position_g, ref.heading;
    ++fallbacks_;
  }
  if (params_.attitude_lag) {
    const Eigen::Vector2d offset = command_.head<2>() - input.r_g.head<2>();
    lag_drive_ = gains_.stiffness.head<2>().cwiseProduct(offset) -
                 gains_.damping.head<2>().cwiseProduct(input.v_g.head<2>());
  }
  GuidanceCommand out;
  out.position_g = command_.head<3>();
  out.heading = command_[3];
  return out;
}

GuidanceCommand MpcGuidance::reference_command(const GuidanceInput& input) const {
  GuidanceCommand c;
  c.position_g = input.reference.eta.head<3>();
  c.heading = input.reference.eta[kChannelHeading];
  return c;
}

Eigen::Vector4d MpcGuidance::disturbance_estimate() const {
  return observer_ ? observer_->disturbance() : Eigen::Vector4d::Zero();
}

std::vector<State8> MpcGuidance::predicted_states() const {
  std::vector<State8> out;
  if (!have_plan_) return out;
  for (int k = 1; k <= problem_->horizon(); ++k) out.push_back(problem_->state(plan_->z.data(), k));
  return out;
}

void MpcGuidance::predict_reference(const GuidanceInput& input, ProblemData& data,
                                    std::vector<Eigen::Vector4d>& eta_ddot) const {
  const int N = params_.horizon;
  data.eta.resize(N);
  data.eta_dot.resize(N);
  eta_ddot.resize(N);
  const MissionView& mission = input.mission;
  if (mission.reference_filter == nullptr) {
    // Without the filter the best forecast is the present reference, held.
    for (int j = 0; j < N; ++j) {
      data.eta[j] = input.reference.eta;
      data.eta_dot[j].setZero();
      eta_ddot[j].setZero();
    }
    return;
  }
  ReferenceFilter filter = *mission.reference_filter;
  // A copy of the flight's supervisor, stepped along the prediction: the look-ahead switches
  // waypoints by the supervisor's own acceptance rule and heading unwrapping.
  std::optional<WaypointSupervisor> supervisor;
  if (mission.supervisor != nullptr) supervisor.emplace(*mission.supervisor);
  Eigen::Vector4d target = supervisor ? supervisor->target() : mission.active_target;
  const int shift = plan_age_ + 1;
  for (int j = 1; j <= N; ++j) {
    filter.step(target, params_.step);
    const ReferenceSample& s = filter.sample();
    data.eta[j - 1] = s.eta;
    data.eta_dot[j - 1] = s.eta_dot;
    eta_ddot[j - 1] = s.eta_ddot;
    // Would the supervisor switch at stage j? Judge by the previous plan where it reaches, else
    // by η (the vehicle follows η closely).
    if (!supervisor || supervisor->active_index() + 1 >= supervisor->waypoints().size()) continue;
    Vector3 p = s.eta.head<3>();
    double psi = s.eta[kChannelHeading];
    if (have_plan_ && j + shift <= N) {
      const State8 x = problem_->state(plan_->z.data(), j + shift);
      p = x.head<3>();
      psi = x[3];
    }
    const double t_stage = input.t + j * params_.step;
    if (supervisor->update(t_stage, p, psi, s.eta[kChannelHeading])) target = supervisor->target();
  }
}

void MpcGuidance::shift_into(int shift, detail::PrimalDual& start) const {
  const int N = params_.horizon;
  const int S = problem_->stage_size();
  const int R = problem_->rows_per_stage();
  std::vector<Eigen::Vector4d> commands(N);
  for (int j = 0; j < N; ++j)
    commands[j] = problem_->command(plan_->z.data(), std::min(j + shift, N - 1));
  // States from the new x0 and d̂ through the model: the start is dynamically feasible.
  start.z = problem_->primal_from_commands(commands);
  start.has_multipliers = false;
  if (!params_.solver.warm_start || !plan_->has_multipliers) return;
  start.z_lower.resize(plan_->z_lower.size());
  start.z_upper.resize(plan_->z_upper.size());
  start.lambda.resize(plan_->lambda.size());
  for (int j = 0; j < N; ++j) {
    const int src = std::min(j + shift, N - 1);
    start.z_lower.segment(j * S, S) = plan_->z_lower.segment(src * S, S);
    start.z_upper.segment(j * S, S) = plan_->z_upper.segment(src * S, S);
    start.lambda.segment(j * R, R) = plan_->lambda.segment(src * R, R);
  }
  start.has_multipliers = true;
}

void MpcGuidance::push_out_of_keep_outs(const ProblemData& data, Eigen::VectorXd& z) const {
  const std::vector<KeepOut>& keep_outs = problem_->keep_outs();
  if (keep_outs.empty()) return;
  // A start inside a keep-out on the line of travel is symmetric: the Newton steps would push it
  // straight back and the plan would stall. Move such points sideways (to the left of the
  // travel direction when exactly on the line), which picks a side deterministically.
  Vector3 travel = data.eta.back().head<3>() - data.x0.head<3>();
  if (travel.norm() < 1.0e-6) travel = Vector3::UnitX();
  for (int k = 1; k <= problem_->horizon(); ++k) {
    const int xi = problem_->state_index(k);
    Vector3 p = z.segment<3>(xi);
    for (const KeepOut& o : keep_outs) {
      const double target = o.radius * 1.02 + 0.01;
      if (o.centre_distance(p) >= target) continue;
      Vector3 d = travel;
      Vector3 e = p - o.center;
      if (o.kind == KeepOut::Kind::Cylinder) {
        d.z() = 0.0;
        e.z() = 0.0;
        if (d.norm() < 1.0e-9) d = Vector3::UnitX();
      }
      d.normalize();
      const double along = e.dot(d);
      Vector3 perp = e - along * d;
      if (perp.norm() < 1.0e-3 * target) {
        perp = Vector3::UnitZ().cross(d);
        if (perp.norm() < 1.0e-9) perp = Vector3::UnitY();
      }
      perp.normalize();
      const double side = std::sqrt(std::max(target * target - along * along, 0.0));
      Vector3 moved = o.center + along * d + side * perp;
      if (o.kind == KeepOut::Kind::Cylinder) moved.z() = p.z();
      p = moved;
    }
    z.segment<3>(xi) = p;
  }
}

void MpcGuidance::solve(const GuidanceInput& input) {
  const int N = params_.horizon;
  ProblemData data;
  Eigen::Vector4d q, q_dot;
  measured(input, q, q_dot);
  data.x0 << q, q_dot;
  data.previous_command = command_;
  data.disturbance = disturbance_estimate();
  data.lag0 = lag_acceleration_;
  std::vector<Eigen::Vector4d> eta_ddot;
  predict_reference(input, data, eta_ddot);
  problem_->set_data(data);

  detail::PrimalDual start;
  if (have_plan_) {
    shift_into(plan_age_ + 1, start);
  } else {
    // Cold start: the commands that would hold the reference exactly in the model,
    // u = η + (c/k) η̇ + η̈/k (eqs 6–7 solved for the input), minus the disturbance.
    std::vector<Eigen::Vector4d> commands(N);
    for (int j = 0; j < N; ++j) {
      commands[j] = data.eta[j] +
                    data.eta_dot[j].cwiseProduct(gains_.damping).cwiseQuotient(gains_.stiffness) +
                    eta_ddot[j].cwiseQuotient(gains_.stiffness) - data.disturbance;
    }
    start.z = problem_->primal_from_commands(commands);
  }
  push_out_of_keep_outs(data, start.z);

  detail::PrimalDual solution;
  detail::SolveOutcome out = solver_->solve(*problem_, start, solution);
  SolveRecord record;
  record.t = input.t;
  record.iterations = out.iterations;
  record.solve_time_ms = out.solve_time_ms;
  record.cpu_time_ms = 1e3 * out.cpu_time_s;
  const double budget_left = params_.solver.max_cpu_time - out.cpu_time_s;
  if (!out.success && !out.cpu_cap_hit && start.has_multipliers && budget_left > 0.0) {
    // A warm start whose multipliers no longer fit (the reference switched, a constraint became
    // active) can send Ipopt into restoration and a spurious "infeasible": retry once from the
    // same primal point with Ipopt's own multiplier initialisation, in what is left of the cap.
    record.retried = true;
    record.first_status = out.status_name;
    start.has_multipliers = false;
    out = solver_->solve(*problem_, start, solution, budget_left);
    record.iterations += out.iterations;
    record.solve_time_ms += out.solve_time_ms;
    record.cpu_time_ms += 1e3 * out.cpu_time_s;
  }
  record.status = out.status_name;

  if (out.success) {
    *plan_ = std::move(solution);
    have_plan_ = true;
    plan_age_ = 0;
    command_ = problem_->command(plan_->z.data(), 0);
    consecutive_failures_ = 0;
    retry_interval_ = 1;
  } else {
    record.fallback = true;
    ++fallbacks_;
    fall_back(input);
    ++consecutive_failures_;
    const int limit = params_.solver.max_consecutive_failures;
    if (limit > 0 && consecutive_failures_ >= limit) {
      skips_left_ = retry_interval_;
      retry_interval_ = std::min(2 * retry_interval_, params_.solver.max_retry_interval);
    }
  }
  log_.push_back(std::move(record));
}

void MpcGuidance::fall_back(const GuidanceInput& input) {
  if (have_plan_ && plan_age_ + 1 < params_.horizon) {
    ++plan_age_;
    command_ = problem_->command(plan_->z.data(), plan_age_);
  } else {
    have_plan_ = false;
    const GuidanceCommand ref = reference_command(input);
    command_ << ref.position_g, ref.heading;
  }
}

GuidanceHealth MpcGuidance::health() const {
  GuidanceHealth h;
  h.decisions = log_.size();
  for (const SolveRecord& r : log_)
    if (r.fallback) ++h.fallbacks;
  return h;
}

std::vector<std::pair<std::string, double>> MpcGuidance::statistics() const {
  std::vector<double> times, iterations;
  std::size_t cpu_caps = 0, iteration_caps = 0, retries = 0, skipped = 0;
  std::map<std::string, int> failed;
  for (const SolveRecord& r : log_) {
    if (r.skipped) {
      ++skipped;
      ++failed[r.status];
      continue;
    }
    times.push_back(r.solve_time_ms);
    iterations.push_back(r.iterations);
    if (r.status == "Maximum_CpuTime_Exceeded") ++cpu_caps;
    if (r.status == "Maximum_Iterations_Exceeded") ++iteration_caps;
    if (r.fallback) ++failed[r.status];
    if (r.retried) ++retries;
  }
  std::sort(times.begin(), times.end());
  std::sort(iterations.begin(), iterations.end());
  std::vector<std::pair<std::string, double>> s = {
      {"solve_time_ms.median", quantile(times, 0.5)},
      {"solve_time_ms.p95", quantile(times, 0.95)},
      {"solve_time_ms.p99", quantile(times, 0.99)},
      {"solve_time_ms.max",
       times.empty() ? std::numeric_limits<double>::quiet_NaN() : times.back()},
      {"iterations_median", quantile(iterations, 0.5)},
      {"fallbacks", static_cast<double>(fallbacks_)},
      {"solves", static_cast<double>(log_.size() - skipped)},
      {"skipped_solves", static_cast<double>(skipped)},
      {"cpu_cap_hits", static_cast<double>(cpu_caps)},
      {"iteration_cap_hits", static_cast<double>(iteration_caps)},
      {"cold_retries", static_cast<double>(retries)},
  };
  for (const auto& [status, count] : failed) s.emplace_back("failed_status." + status, count);
  return s;
}

}  // namespace wayguide::mpc
