#pragma once
/// @file
/// The disturbance library (docs/model.md §6): sinusoids (the paper's default), constants, steps,
/// random walks and sums.
/// Forces are in ground coordinates (N), torques in body coordinates (N m).

#include <limits>
#include <memory>
#include <vector>

#include "wayguide/fields.hpp"
#include "wayguide/vehicle/disturbance.hpp"

namespace wayguide {

/// Per-axis `a_i sin(ω_i t + φ_i)`.
struct SinusoidAxes {
  Vector3 amplitude = Vector3::Zero();          ///< N or N m
  Vector3 angular_frequency = Vector3::Ones();  ///< ω, rad/s
  Vector3 phase = Vector3::Zero();              ///< φ, rad

  /// The fields, once (wayguide/fields.hpp), for the reader of a `type: sinusoid` disturbance's
  /// `force` and `torque` and their tables in docs/scenarios.md; their defaults there are the
  /// paper's (SinusoidalDisturbance::paper()).
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"amplitude", "N (torque: N m)", "a per axis; one number: the same on every axis"},
            self.amplitude);
    v.field({"angular_frequency", "rad/s", "ω per axis"}, self.angular_frequency);
    v.field({"phase", "rad", "φ per axis"}, self.phase);
  }

  Vector3 evaluate(double t) const;
};

/// The paper's disturbance: f_d = 0.2 sin(t) N on each ground axis, τ_d = 0.01 sin(2t) N m on
/// each body axis (docs/model.md §6), with configurable amplitudes, frequencies and phases.
class SinusoidalDisturbance final : public Disturbance {
 public:
  static constexpr const char* kName = "sinusoid";  ///< its name in scenario files
  SinusoidalDisturbance(const SinusoidAxes& force_g, const SinusoidAxes& torque_b);
  /// docs/model.md §6 defaults.
  static SinusoidalDisturbance paper();
  Wrench wrench(double t, const PlantState& state) const override;
  void reset(std::uint64_t seed, double duration) override;
  /// Prepares the wrench at t, t + dt/2 and t + dt. Each distinct (ω, φ) is one phasor
  /// (sin, cos) turned by ω dt/2 twice a step, from exact values at the first step, after a
  /// jump in time and every kAnchorSteps steps: sin()'s wrench to within the rounding of ω t
  /// (5e-13 N after 1000 s at 7.3 rad/s), without its calls. Another time is evaluated with sin().
  void begin_step(double t, double dt) const override;
  const SinusoidAxes& force() const { return force_; }
  const SinusoidAxes& torque() const { return torque_; }

  /// Steps between exact evaluations of the phasors.
  static constexpr int kAnchorSteps = 256;

 private:
  Wrench evaluate(double t) const;
  Wrench from_phasors() const;

  // One sinusoid sin(ω t + φ) that one or more of the six axes share.
  struct Phasor {
    double omega = 0.0;
    double phase = 0.0;
    double sin_half = 0.0;  // sin, cos of ω dt/2
    double cos_half = 1.0;
    double s = 0.0;  // sin, cos of ω t + φ now
    double c = 1.0;
  };

  SinusoidAxes force_;
  SinusoidAxes torque_;
  // Not shared between threads (every run builds its own disturbance).
  mutable std::vector<Phasor> phasors_;
  int axis_phasor_[6] = {};  // force x, y, z, torque x, y, z → index into phasors_
  mutable double step_dt_ = 0.0;
  mutable double next_t_ = std::numeric_limits<double>::quiet_NaN();  // t + dt of the last step
  mutable int steps_since_anchor_ = 0;
  mutable double prepared_t_[3] = {std::numeric_limits<double>::quiet_NaN(),
                                   std::numeric_limits<double>::quiet_NaN(),
                                   std::numeric_limits<double>::quiet_NaN()};
  mutable Wrench prepared_[3];
};

/// A constant wrench.
class ConstantDisturbance final : public Disturbance {
 public:
  explicit ConstantDisturbance(const Wrench& wrench) : wrench_(wrench) {}
  Wrench wrench(double t, const PlantState& state) const override;

 private:
  Wrench wrench_;
};

/// Zero before `start_time` (s), `wrench` from then on (until `end_time`, if finite).
class StepDisturbance final : public Disturbance {
 public:
  StepDisturbance(double start_time, double end_time, const Wrench& wrench);
  Wrench wrench(double t, const PlantState& state) const override;

 private:
  double start_time_;
  double end_time_;
  Wrench wrench_;
};

/// A random walk per axis: the wrench starts at zero and moves by independent normal increments
/// of variance q² Δ every `sample_time` Δ (a Wiener process of intensity q sampled, linear in
/// between, so that RK4 sees a continuous function). Its peak over a flight is not known in
/// advance: the disturbance of unknown bound.
struct RandomWalkParams {
  Vector3 force_intensity{0.05, 0.05, 0.05};   ///< q of each ground force axis, N/√s
  Vector3 torque_intensity = Vector3::Zero();  ///< q of each body torque axis, N m/√s
  double sample_time = 0.1;                    ///< Δ, s
  double start_time = 0.0;                     ///< s: zero before it

  /// The fields, once (wayguide/fields.hpp), for the reader of a `type: random_walk` disturbance
  /// and its table in docs/scenarios.md.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"force_intensity", "N/√s", "q per ground axis: the force's std after t s is q √t",
             FieldRule::NonNegative},
            self.force_intensity);
    v.field({"torque_intensity", "N m/√s", "q per body axis, the same for the torque",
             FieldRule::NonNegative},
            self.torque_intensity);
    v.field(
        {"sample_time", "s", "Δ between the walk's samples (1e-3 to 10 s)", FieldRule::Positive},
        self.sample_time);
    v.field({"start_time", "s", "the walk starts from zero at this time", FieldRule::NonNegative},
            self.start_time);
  }

  /// Throws std::invalid_argument naming the field and the bad value.
  void validate() const;
};

class RandomWalkDisturbance final : public Disturbance {
 public:
  static constexpr const char* kName = "random_walk";  ///< its name in scenario files
  explicit RandomWalkDisturbance(const RandomWalkParams& params);
  Wrench wrench(double t, const PlantState& state) const override;
  /// Draws the walk for `duration` s; throws std::invalid_argument when it would need more than
  /// 10⁷ samples.
  void reset(std::uint64_t seed, double duration) override;

 private:
  RandomWalkParams params_;
  std::vector<Wrench> samples_;
};

/// The sum of several disturbances.
class SumDisturbance final : public Disturbance {
 public:
  void add(std::unique_ptr<Disturbance> term) { terms_.push_back(std::move(term)); }
  Wrench wrench(double t, const PlantState& state) const override;
  void reset(std::uint64_t seed, double duration) override;
  void begin_step(double t, double dt) const override;
  std::size_t size() const { return terms_.size(); }

 private:
  std::vector<std::unique_ptr<Disturbance>> terms_;
};

}  // namespace wayguide
