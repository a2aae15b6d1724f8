#pragma once
/// @file
/// What the guidance sees when it is not the true state: white Gaussian noise on position,
/// velocity, heading and heading rate (none on the attitude and body rates), and a pure
/// transport delay (the guidance at t sees the noisy measurement taken at t − delay; before the
/// first such sample, the initial one).
/// The inner loops still use the true state: this models the guidance's own sensing (e.g. a
/// motion-capture or GNSS position fed to the supervisory loop), not the autopilot's.

#include <cstdint>
#include <deque>

#include "wayguide/fields.hpp"
#include "wayguide/sim/random.hpp"
#include "wayguide/sim/simulator.hpp"

namespace wayguide {

struct MeasurementParams {
  double position_noise = 0.0;      ///< σ of each position component, m
  double velocity_noise = 0.0;      ///< σ of each velocity component, m/s
  double heading_noise = 0.0;       ///< σ of ψ, rad
  double heading_rate_noise = 0.0;  ///< σ of ψ̇, rad/s
  double delay = 0.0;  ///< s; rounded to whole guidance steps by when measure() is called

  /// The fields, once (wayguide/fields.hpp): file keys, units, rules and meanings, from which
  /// validate(), the scenario and campaign readers and the table in docs/scenarios.md follow.
  template <class Self, class Visitor>
  static void visit_fields(Self& self, Visitor& v) {
    v.field({"position_noise", "m", "σ of the noise on each position component",
             FieldRule::NonNegative},
            self.position_noise);
    v.field({"velocity_noise", "m/s", "σ of the noise on each velocity component",
             FieldRule::NonNegative},
            self.velocity_noise);
    v.field({"heading_noise", "rad", "σ of the noise on ψ", FieldRule::NonNegative},
            self.heading_noise);
    v.field({"heading_rate_noise", "rad/s", "σ of the noise on ψ̇", FieldRule::NonNegative},
            self.heading_rate_noise);
    v.field({"delay", "s",
             "the guidance at t sees the newest sample taken at or before t − delay (whole steps)",
             FieldRule::NonNegative},
            self.delay);
  }

  /// Throws std::invalid_argument naming the field and the bad value.
  void validate() const;
  bool ideal() const;  ///< no noise and no delay
};

class NoisyDelayedMeasurement final : public MeasurementModel {
 public:
  explicit NoisyDelayedMeasurement(const MeasurementParams& params);
  /// Call at non-decreasing t. Noise is drawn once per call, at the time the sample is taken.
  void measure(double t, const PlantState& truth, GuidanceInput& out) override;
  void reset(std::uint64_t seed) override;
  const MeasurementParams& params() const { return params_; }

 private:
  struct Sample {
    double t;
    Vector3 r_g, v_g;
    double heading, heading_rate;
    Matrix3 D_bg;
    Vector3 w_b;
  };
  MeasurementParams params_;
  SeededRandom rng_{0};
  std::deque<Sample> buffer_;
};

}  // namespace wayguide
