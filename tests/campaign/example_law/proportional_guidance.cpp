#include "proportional_guidance.hpp"

#include <memory>

#include "wayguide/scenario/guidance_registry.hpp"

namespace wayguide::example {

void ProportionalParams::validate() const {
  if (!(gain >= 0.0 && gain <= 10.0))
    throw std::invalid_argument("gain must be in [0, 10], got " + std::to_string(gain));
}

ProportionalGuidance::ProportionalGuidance(const ProportionalParams& params) : params_(params) {
  params_.validate();
}

GuidanceCommand ProportionalGuidance::update(const GuidanceInput& input) {
  GuidanceCommand cmd;
  const Vector3 target = input.reference.eta.head<3>();
  cmd.position_g = target + params_.gain * (target - input.r_g);
  cmd.heading = input.reference.eta[3];
  correction_ = (cmd.position_g - target).norm();
  return cmd;
}

const std::vector<SignalInfo>& ProportionalGuidance::signals() const {
  static const std::vector<SignalInfo> signals = {
      {"correction", "m", "size of the proportional correction, ‖r̄ − η_{1:3}‖"}};
  return signals;
}

SignalValues ProportionalGuidance::signal_values() const {
  SignalValues v;
  v.push(correction_);
  return v;
}

namespace {

// Reads guidance.proportional: {gain: k}; a bad value is a ConfigError naming file, line, key.
std::unique_ptr<Guidance> build(config::YamlMap& map,
                                const scenario::GuidanceContext& /*context*/) {
  ProportionalParams p;
  p.gain = map.nonnegative("gain", p.gain);
  try {
    return std::make_unique<ProportionalGuidance>(p);
  } catch (const std::invalid_argument& e) {
    map.fail("gain", e.what());
  }
}

}  // namespace
}  // namespace wayguide::example

// The one line that makes it a law of every registry built from this binary's list.
WAYGUIDE_GUIDANCE_LAW(proportional, {"proportional",
                                     "reference plus a proportional correction (the worked "
                                     "example of docs/architecture.md)",
                                     wayguide::example::build});
