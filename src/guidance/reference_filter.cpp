#include "wayguide/guidance/reference_filter.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>
#include <utility>

namespace wayguide {

bool ReferenceFilterParams::limited() const {
  return std::isfinite(max_speed) || std::isfinite(max_acceleration) || std::isfinite(max_jerk);
}

void ReferenceFilterParams::validate() const {
  validate_fields(*this, "reference");
  // The limits: each > 0 and, when one is finite, all finite.
  const std::pair<const char*, double> limits[] = {
      {"max_speed", max_speed}, {"max_acceleration", max_acceleration}, {"max_jerk", max_jerk}};
  for (const auto& [key, value] : limits) {
    if (!(value > 0.0)) {
      std::ostringstream msg;
      msg << "reference." << key << " must be > 0, got " << value;
      throw std::invalid_argument(msg.str());
    }
    if (limited() && !std::isfinite(value)) {
      std::ostringstream msg;
      msg << "reference." << key
          << " must be finite when another reference limit is given (speed, acceleration and "
             "jerk are limited together)";
      throw std::invalid_argument(msg.str());
    }
  }
}

// ---- JerkLimitedProfile ----------------------------------------------------------------------

JerkLimitedProfile::JerkLimitedProfile(double distance, double V, double A, double J) {
  if (!(distance >= 0.0 && std::isfinite(distance)))
    throw std::invalid_argument("a leg's distance must be finite and >= 0");
  if (!(V > 0.0 && A > 0.0 && J > 0.0 && std::isfinite(V) && std::isfinite(A) && std::isfinite(J)))
    throw std::invalid_argument("a leg's speed, acceleration and jerk limits must be > 0");
  distance_ = distance;
  // Speeding up to v and back down again covers v (2 Tj + Tc): with Tj = A/J and Tc = v/A − A/J
  // when the acceleration saturates (v ≥ A²/J), Tj = √(v/J) and Tc = 0 otherwise.
  const auto ramp = [A, J](double v, double& tj, double& tc) {
    if (v * J >= A * A) {
      tj = A / J;
      tc = v / A - A / J;
    } else {
      tj = std::sqrt(v / J);
      tc = 0.0;
    }
  };
  double tj = 0.0, tc = 0.0, cruise = 0.0, v = V;
  ramp(V, tj, tc);
  if (V * (2.0 * tj + tc) <= distance) {
    cruise = (distance - V * (2.0 * tj + tc)) / V;
  } else {
    // Too short to reach V: the peak speed that covers the distance exactly (closed form).
    v = std::cbrt(distance * distance * J / 4.0);  // 2 v √(v/J) = d
    if (v * J >= A * A) v = 0.5 * A * (-A / J + std::sqrt(A * A / (J * J) + 4.0 * distance / A));
    v = std::min(v, V);
    ramp(v, tj, tc);
    tc = std::max(tc, 0.0);
  }
  peak_speed_ = v;
  const double j = tj > 0.0 ? J : 0.0;
  length_ = {tj, tc, tj, cruise, tj, tc, tj};
  jerk_ = {j, 0.0, -j, 0.0, -j, 0.0, j};
  start_[0] = State{};
  for (std::size_t k = 0; k < 7; ++k) {
    const State& s = start_[k];
    const double t = length_[k], jk = jerk_[k];
    start_[k + 1] = State{s.s + s.v * t + s.a * t * t / 2.0 + jk * t * t * t / 6.0,
                          s.v + s.a * t + jk * t * t / 2.0, s.a + jk * t};
    duration_ += t;
  }
  // Round-off leaves the end a hair off rest at the distance: it is put there exactly.
  start_[7] = State{distance, 0.0, 0.0};
}

JerkLimitedProfile::State JerkLimitedProfile::at(double t) const {
  if (!(t > 0.0)) return start_[0];
  for (std::size_t k = 0; k < 7; ++k) {
    if (t < length_[k]) {
      const State& s = start_[k];
      const double jk = jerk_[k];
      return State{s.s + s.v * t + s.a * t * t / 2.0 + jk * t * t * t / 6.0,
                   s.v + s.a * t + jk * t * t / 2.0, s.a + jk * t};
    }
    t -= length_[k];
  }
  return start_[7];
}

// ---- ReferenceFilter -------------------------------------------------------------------------

ReferenceFilter::ReferenceFilter(const ReferenceFilterParams& params)
    : params_((params.validate(), params)) {}

void ReferenceFilter::reset(const Eigen::Vector4d& initial) {
  sample_ = ReferenceSample{};
  sample_.eta = initial;
  heading_state_ = sample_;
  in_leg_ = false;
  has_pending_ = false;
  leg_time_ = 0.0;
}

void ReferenceFilter::discretise(double dt) {
  const double p = params_.pole;
  // Augmented exponential exp([[A, B], [0, 0]] dt) = [[Φ, Γ], [0, 1]].
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 1) = 1.0;
  m(1, 2) = 1.0;
  m(2, 0) = -p * p * p;
  m(2, 1) = -3.0 * p * p;
  m(2, 2) = -3.0 * p;
  m(2, 3) = p * p * p;
  const Eigen::Matrix4d e = (m * dt).exp();
  phi_ = e.topLeftCorner<3, 3>();
  gamma_ = e.topRightCorner<3, 1>();
  cached_dt_ = dt;
}

void ReferenceFilter::step_filter(ReferenceSample& state, const Eigen::Vector4d& target,
                                  double dt) {
  if (dt != cached_dt_) discretise(dt);
  Eigen::Matrix<double, 3, 4> x;
  x.row(0) = state.eta.transpose();
  x.row(1) = state.eta_dot.transpose();
  x.row(2) = state.eta_ddot.transpose();
  const Eigen::Matrix<double, 3, 4> next = phi_ * x + gamma_ * target.transpose();
  state.eta = next.row(0).transpose();
  state.eta_dot = next.row(1).transpose();
  state.eta_ddot = next.row(2).transpose();
}

void ReferenceFilter::start_leg(const Eigen::Vector3d& goal, double leg_speed) {
  leg_start_ = sample_.eta.head<3>();
  leg_goal_ = goal;
  const Eigen::Vector3d d = goal - leg_start_;
  const double length = d.norm();
  const double speed = std::isfinite(leg_speed) && leg_speed > 0.0
                           ? std::min(leg_speed, params_.max_speed)
                           : params_.max_speed;
  leg_direction_ = length > 0.0 ? Eigen::Vector3d(d / length) : Eigen::Vector3d::Zero();
  leg_ = JerkLimitedProfile(length, speed, params_.max_acceleration, params_.max_jerk);
  leg_time_ = 0.0;
  in_leg_ = true;
}

void ReferenceFilter::step(const Eigen::Vector4d& target, double dt, double leg_speed) {
  if (!params_.limited()) {
    step_filter(sample_, target, dt);
    return;
  }
  // The heading on its own filter (only its fourth channel is used).
  step_filter(heading_state_, target, dt);
  sample_.eta[3] = heading_state_.eta[3];
  sample_.eta_dot[3] = heading_state_.eta_dot[3];
  sample_.eta_ddot[3] = heading_state_.eta_ddot[3];

  const Eigen::Vector3d goal = target.head<3>();
  if (in_leg_) {
    if (goal != leg_goal_) {
      has_pending_ = true;
      pending_goal_ = goal;
      pending_speed_ = leg_speed;
    }
  } else if (goal != sample_.eta.head<3>()) {
    start_leg(goal, leg_speed);
  }
  if (!in_leg_) return;
  leg_time_ += dt;
  const JerkLimitedProfile::State s = leg_.at(leg_time_);
  if (leg_time_ >= leg_.duration()) {
    // At rest on the goal, exactly; a target that came meanwhile starts the next leg.
    sample_.eta.head<3>() = leg_goal_;
    sample_.eta_dot.head<3>().setZero();
    sample_.eta_ddot.head<3>().setZero();
    in_leg_ = false;
    if (has_pending_) {
      has_pending_ = false;
      if (pending_goal_ != leg_goal_) start_leg(pending_goal_, pending_speed_);
    }
    return;
  }
  sample_.eta.head<3>() = leg_start_ + s.s * leg_direction_;
  sample_.eta_dot.head<3>() = s.v * leg_direction_;
  sample_.eta_ddot.head<3>() = s.a * leg_direction_;
}

}  // namespace wayguide
