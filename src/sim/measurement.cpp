#include "wayguide/sim/measurement.hpp"

#include "wayguide/math/rotation.hpp"

namespace wayguide {

void MeasurementParams::validate() const { validate_fields(*this, "measurement"); }

bool MeasurementParams::ideal() const {
  return position_noise == 0.0 && velocity_noise == 0.0 && heading_noise == 0.0 &&
         heading_rate_noise == 0.0 && delay == 0.0;
}

NoisyDelayedMeasurement::NoisyDelayedMeasurement(const MeasurementParams& params)
    : params_((params.validate(), params)) {}

void NoisyDelayedMeasurement::reset(std::uint64_t seed) {
  rng_ = SeededRandom(derive_seed(seed, 0x6d656173ULL));
  buffer_.clear();
}

void NoisyDelayedMeasurement::measure(double t, const PlantState& truth, GuidanceInput& out) {
  const HeadingMeasurement h = measure_heading(truth);
  Sample s{t, truth.r_g, truth.v_g, h.heading, h.heading_rate, truth.D_bg, truth.w_b};
  // Draw in a fixed order whatever the σ, so that changing one σ leaves the others' noise alone.
  for (int i = 0; i < 3; ++i) s.r_g[i] += params_.position_noise * rng_.normal();
  for (int i = 0; i < 3; ++i) s.v_g[i] += params_.velocity_noise * rng_.normal();
  s.heading = wrap_angle(s.heading + params_.heading_noise * rng_.normal());
  s.heading_rate += params_.heading_rate_noise * rng_.normal();
  buffer_.push_back(s);

  // Keep the newest sample not younger than t − delay (half a microsecond of slack absorbs the
  // rounding of k·T), and drop everything older than it.
  const double due = t - params_.delay + 5e-7;
  while (buffer_.size() > 1 && buffer_[1].t <= due) buffer_.pop_front();
  const Sample& seen = buffer_.front();
  out.r_g = seen.r_g;
  out.v_g = seen.v_g;
  out.heading = seen.heading;
  out.heading_rate = seen.heading_rate;
  out.D_bg = seen.D_bg;
  out.w_b = seen.w_b;
}

}  // namespace wayguide
