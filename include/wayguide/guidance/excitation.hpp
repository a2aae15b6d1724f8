#pragma once
/// @file
/// An excitation flight for identification: instead of guiding to waypoints, command
/// the inner loops (eqs 4–5) with a rich setpoint around a hover point, so that the log of the
/// flight identifies the closed loop (the estimators target fits eqs 6–7 to it). Per channel
/// (x, y, z, heading) the setpoint is `u_i(t) = centre_i + a_i s_i(t − t0)` after `t0` s of hover,
/// with `s_i` a pseudo-random binary sequence (±1 held over `prbs_hold` s, seeded, independent per
/// channel) or a linear chirp from `chirp_f0` to `chirp_f1` Hz over `chirp_duration` s (repeated),
/// phase-shifted per channel so that the channels are not collinear. The reference η is ignored.

#include <cstdint>
#include <string>

#include "wayguide/guidance/guidance.hpp"

namespace wayguide {

enum class ExcitationType {
  Prbs,   ///< pseudo-random binary sequence
  Chirp,  ///< linear sweep of frequency
};

struct ExcitationParams {
  ExcitationType type = ExcitationType::Prbs;
  Eigen::Vector4d amplitude{0.1, 0.1, 0.1,
                            0.1};        ///< a_i: m, m, m, rad (small: tilt couples the channels)
  bool centre_at_first_waypoint = true;  ///< else `centre`
  Eigen::Vector4d centre{0.0, 0.0, 1.0, 0.0};  ///< hover point (x, y, z, ψ): m, rad
  double start_time = 3.0;  ///< t0: hover before the excitation starts, s (≥ 0)
  double prbs_hold =
      1.2;  ///< clock period of the PRBS, s (≥ 0.001); slow against the attitude loop
  double chirp_f0 = 0.05;        ///< Hz (> 0)
  double chirp_f1 = 1.0;         ///< Hz (> chirp_f0)
  double chirp_duration = 30.0;  ///< s (> 0)
  std::uint64_t seed = 1;        ///< PRBS draws; the same seed gives the same flight

  /// Throws std::invalid_argument naming the field and the bad value.
  void validate() const;
};

/// The excitation signal alone, s_i(τ) ∈ [−1, 1] for τ ≥ 0: a pure function of (params, τ).
double excitation_signal(const ExcitationParams& params, int channel, double tau);

class ExcitationGuidance final : public Guidance {
 public:
  /// The name it is registered and logged under (the only place the name is spelled).
  static constexpr const char* kName = "excitation";

  explicit ExcitationGuidance(const ExcitationParams& params);

  void reset(const GuidanceInput& initial) override;
  GuidanceCommand update(const GuidanceInput& input) override;
  std::string name() const override { return kName; }

  const ExcitationParams& params() const { return params_; }

 private:
  ExcitationParams params_;
  Eigen::Vector4d centre_ = Eigen::Vector4d::Zero();
};

}  // namespace wayguide
