#include "wayguide/guidance/excitation.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace wayguide {
namespace {

void require(bool ok, const std::string& name, double value, const char* what) {
  if (!ok) {
    std::ostringstream msg;
    msg << "excitation." << name << " must be " << what << ", got " << value;
    throw std::invalid_argument(msg.str());
  }
}

/// SplitMix64: a stateless hash, so that the PRBS level at any time is a pure function of the
/// seed, the channel and the clock index (no generator state to carry or reset).
std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

}  // namespace

void ExcitationParams::validate() const {
  for (int i = 0; i < 4; ++i) {
    require(std::isfinite(amplitude[i]) && amplitude[i] >= 0.0,
            "amplitude[" + std::to_string(i) + "]", amplitude[i], ">= 0");
    require(std::isfinite(centre[i]), "centre[" + std::to_string(i) + "]", centre[i], "finite");
  }
  require(std::isfinite(start_time) && start_time >= 0.0, "start_time", start_time, ">= 0");
  // A hold of 1e-300 s made the clock tau/hold overflow its conversion: the sequence never
  // switched and the flight carried no excitation. Below a millisecond a PRBS is no excitation
  // a closed loop could follow anyway.
  require(std::isfinite(prbs_hold) && prbs_hold >= 1e-3, "prbs_hold", prbs_hold, ">= 0.001 s");
  require(std::isfinite(chirp_f0) && chirp_f0 > 0.0, "chirp_f0", chirp_f0, "> 0");
  require(std::isfinite(chirp_f1) && chirp_f1 > chirp_f0, "chirp_f1", chirp_f1, "> chirp_f0");
  require(std::isfinite(chirp_duration) && chirp_duration > 0.0, "chirp_duration", chirp_duration,
          "> 0");
}

double excitation_signal(const ExcitationParams& p, int channel, double tau) {
  if (tau < 0.0) return 0.0;
  if (p.type == ExcitationType::Prbs) {
    const auto clock = static_cast<std::uint64_t>(std::floor(tau / p.prbs_hold));
    const std::uint64_t h =
        mix(p.seed ^ mix(static_cast<std::uint64_t>(channel) + 1) ^ mix(clock + 0x1234567ULL));
    return (h & 1ULL) ? 1.0 : -1.0;
  }
  // Chirp: phase 2π (f0 τ + (f1 − f0) τ² / (2 T)), restarted every T; channels a quarter of the
  // sweep apart so that they are excited at different frequencies at any one time.
  const double shifted = tau + 0.25 * p.chirp_duration * channel;
  const double s = std::fmod(shifted, p.chirp_duration);
  const double phase =
      2.0 * M_PI * (p.chirp_f0 * s + (p.chirp_f1 - p.chirp_f0) * s * s / (2.0 * p.chirp_duration));
  return std::sin(phase);
}

ExcitationGuidance::ExcitationGuidance(const ExcitationParams& params)
    : params_((params.validate(), params)) {}

void ExcitationGuidance::reset(const GuidanceInput& initial) {
  centre_ = params_.centre;
  if (params_.centre_at_first_waypoint && initial.mission.waypoints != nullptr &&
      !initial.mission.waypoints->empty()) {
    const Waypoint& w = initial.mission.waypoints->front();
    centre_ << w.position_g, w.heading;
  }
}

GuidanceCommand ExcitationGuidance::update(const GuidanceInput& input) {
  const double tau = input.t - params_.start_time;
  GuidanceCommand cmd;
  Eigen::Vector4d u = centre_;
  for (int i = 0; i < 4; ++i) u[i] += params_.amplitude[i] * excitation_signal(params_, i, tau);
  cmd.position_g = u.head<3>();
  cmd.heading = u[3];
  return cmd;
}

}  // namespace wayguide
