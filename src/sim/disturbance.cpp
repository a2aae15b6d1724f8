#include "wayguide/sim/disturbances.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "wayguide/sim/random.hpp"

namespace wayguide {

Vector3 SinusoidAxes::evaluate(double t) const {
  // The paper's axes share frequency and phase: one sine serves all three then.
  const double sx = std::sin(angular_frequency.x() * t + phase.x());
  const bool same_y = angular_frequency.y() == angular_frequency.x() && phase.y() == phase.x();
  const bool same_z = angular_frequency.z() == angular_frequency.x() && phase.z() == phase.x();
  const double sy = same_y ? sx : std::sin(angular_frequency.y() * t + phase.y());
  const double sz = same_z ? sx : std::sin(angular_frequency.z() * t + phase.z());
  return {amplitude.x() * sx, amplitude.y() * sy, amplitude.z() * sz};
}

SinusoidalDisturbance::SinusoidalDisturbance(const SinusoidAxes& force_g,
                                             const SinusoidAxes& torque_b)
    : force_(force_g), torque_(torque_b) {
  for (const SinusoidAxes* axes : {&force_, &torque_}) {
    if (!axes->amplitude.allFinite() || !axes->angular_frequency.allFinite() ||
        !axes->phase.allFinite())
      throw std::invalid_argument(
          "sinusoidal disturbance: amplitude, frequency and phase must be finite");
  }
  // The paper's axes share frequency and phase: two phasors serve all six.
  for (int axis = 0; axis < 6; ++axis) {
    const SinusoidAxes& a = axis < 3 ? force_ : torque_;
    const double omega = a.angular_frequency[axis % 3];
    const double phase = a.phase[axis % 3];
    std::size_t i = 0;
    while (i < phasors_.size() && !(phasors_[i].omega == omega && phasors_[i].phase == phase)) ++i;
    if (i == phasors_.size()) phasors_.push_back({omega, phase});
    axis_phasor_[axis] = static_cast<int>(i);
  }
}

void SinusoidalDisturbance::reset(std::uint64_t /*seed*/, double /*duration*/) {
  // The next step starts from exact values: a flight after a reset gives the same numbers.
  next_t_ = std::numeric_limits<double>::quiet_NaN();
  steps_since_anchor_ = 0;
  for (double& t : prepared_t_) t = std::numeric_limits<double>::quiet_NaN();
}

Wrench SinusoidalDisturbance::from_phasors() const {
  Wrench w;
  for (int i = 0; i < 3; ++i) {
    w.force_g[i] = force_.amplitude[i] * phasors_[static_cast<std::size_t>(axis_phasor_[i])].s;
    w.torque_b[i] =
        torque_.amplitude[i] * phasors_[static_cast<std::size_t>(axis_phasor_[3 + i])].s;
  }
  return w;
}

void SinusoidalDisturbance::begin_step(double t, double dt) const {
  const double half = 0.5 * dt;  // the plant's stage times, computed as it computes them
  if (dt != step_dt_) {
    step_dt_ = dt;
    for (Phasor& p : phasors_) {
      p.sin_half = std::sin(p.omega * half);
      p.cos_half = std::cos(p.omega * half);
    }
    next_t_ = std::numeric_limits<double>::quiet_NaN();
  }
  // The step follows the last one when it starts where that one ended (k T and (k − 1) T + T
  // may differ in their last bit); otherwise, and every kAnchorSteps, start from sin and cos.
  const bool follows = std::abs(t - next_t_) <= 1e-9 * std::max(1.0, std::abs(t));
  if (!follows || ++steps_since_anchor_ >= kAnchorSteps) {
    steps_since_anchor_ = 0;
    for (Phasor& p : phasors_) {
      p.s = std::sin(p.omega * t + p.phase);
      p.c = std::cos(p.omega * t + p.phase);
    }
  }
  const double times[3] = {t, t + half, t + dt};
  for (int stage = 0; stage < 3; ++stage) {
    if (stage > 0) {
      for (Phasor& p : phasors_) {
        const double s = p.s * p.cos_half + p.c * p.sin_half;
        p.c = p.c * p.cos_half - p.s * p.sin_half;
        p.s = s;
      }
    }
    prepared_t_[stage] = times[stage];
    prepared_[stage] = from_phasors();
  }
  next_t_ = t + dt;
}

SinusoidalDisturbance SinusoidalDisturbance::paper() {
  SinusoidAxes force;
  force.amplitude = Vector3::Constant(0.2);
  force.angular_frequency = Vector3::Constant(1.0);
  SinusoidAxes torque;
  torque.amplitude = Vector3::Constant(0.01);
  torque.angular_frequency = Vector3::Constant(2.0);
  return SinusoidalDisturbance(force, torque);
}

Wrench SinusoidalDisturbance::evaluate(double t) const {
  return {force_.evaluate(t), torque_.evaluate(t)};
}

Wrench SinusoidalDisturbance::wrench(double t, const PlantState& /*state*/) const {
  for (int i = 0; i < 3; ++i)
    if (prepared_t_[i] == t) return prepared_[i];
  return evaluate(t);
}

Wrench ConstantDisturbance::wrench(double /*t*/, const PlantState& /*state*/) const {
  return wrench_;
}

StepDisturbance::StepDisturbance(double start_time, double end_time, const Wrench& wrench)
    : start_time_(start_time), end_time_(end_time), wrench_(wrench) {
  if (!std::isfinite(start_time) || !(end_time > start_time))
    throw std::invalid_argument("step disturbance: need a finite start time before the end time");
}

Wrench StepDisturbance::wrench(double t, const PlantState& /*state*/) const {
  if (t >= start_time_ && t < end_time_) return wrench_;
  return {};
}

void RandomWalkParams::validate() const {
  validate_fields(*this, RandomWalkDisturbance::kName);
  if (!(sample_time >= 1e-3 && sample_time <= 10.0))
    throw std::invalid_argument("random_walk.sample_time must be between 1e-3 and 10 s, got " +
                                std::to_string(sample_time));
}

RandomWalkDisturbance::RandomWalkDisturbance(const RandomWalkParams& params)
    : params_((params.validate(), params)) {}

void RandomWalkDisturbance::reset(std::uint64_t seed, double duration) {
  const double span = std::max(0.0, duration - params_.start_time);
  const double count = std::ceil(span / params_.sample_time) + 2.0;
  if (!(count <= 1e7))
    throw std::invalid_argument("random_walk: a flight of " + std::to_string(duration) +
                                " s at sample_time " + std::to_string(params_.sample_time) +
                                " s needs more than 10^7 samples; raise sample_time");
  SeededRandom rng(derive_seed(seed, 0x52574C4BULL));  // "RWLK"
  const double root = std::sqrt(params_.sample_time);
  samples_.assign(static_cast<std::size_t>(count), Wrench{});
  for (std::size_t k = 1; k < samples_.size(); ++k) {
    Wrench w = samples_[k - 1];
    for (int i = 0; i < 3; ++i) w.force_g[i] += params_.force_intensity[i] * root * rng.normal();
    for (int i = 0; i < 3; ++i) w.torque_b[i] += params_.torque_intensity[i] * root * rng.normal();
    samples_[k] = w;
  }
}

Wrench RandomWalkDisturbance::wrench(double t, const PlantState& /*state*/) const {
  if (samples_.empty() || !(t > params_.start_time)) return {};
  const std::size_t last = samples_.size() - 1;
  // Clamped before the conversion: past the drawn span the walk holds its last sample.
  const double x =
      std::min((t - params_.start_time) / params_.sample_time, static_cast<double>(last));
  const std::size_t k = std::min(static_cast<std::size_t>(x), last - 1);
  const double f = std::min(x - static_cast<double>(k), 1.0);
  const Wrench& a = samples_[k];
  const Wrench& b = samples_[k + 1];
  return {a.force_g + f * (b.force_g - a.force_g), a.torque_b + f * (b.torque_b - a.torque_b)};
}

Wrench SumDisturbance::wrench(double t, const PlantState& state) const {
  if (terms_.size() == 1)
    return terms_.front()->wrench(t, state);  // the common case, on the hot path
  Wrench total;
  for (const auto& term : terms_) {
    const Wrench w = term->wrench(t, state);
    total.force_g += w.force_g;
    total.torque_b += w.torque_b;
  }
  return total;
}

void SumDisturbance::begin_step(double t, double dt) const {
  for (const auto& term : terms_) term->begin_step(t, dt);
}

void SumDisturbance::reset(std::uint64_t seed, double duration) {
  // Each term draws from its own stream so that adding a term does not change the others.
  std::uint64_t k = 0;
  for (auto& term : terms_) term->reset(seed ^ (0x9E3779B97F4A7C15ULL * ++k), duration);
}

}  // namespace wayguide
