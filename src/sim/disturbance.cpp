#include "wayguide/sim/disturbances.hpp"

#include <cmath>
#include <stdexcept>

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
  for (int i = 0; i < 2; ++i)
    if (cached_t_[i] == t) return cached_[i];
  cached_t_[next_slot_] = t;
  cached_[next_slot_] = evaluate(t);
  const Wrench& w = cached_[next_slot_];
  next_slot_ ^= 1;
  return w;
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

void SumDisturbance::reset(std::uint64_t seed, double duration) {
  // Each term draws from its own stream so that adding a term does not change the others.
  std::uint64_t k = 0;
  for (auto& term : terms_) term->reset(seed ^ (0x9E3779B97F4A7C15ULL * ++k), duration);
}

}  // namespace wayguide
