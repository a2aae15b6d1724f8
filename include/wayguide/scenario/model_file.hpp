#pragma once
/// @file
/// The model file `wayguide identify` writes (model.yaml) as the guidance reads it back: per
/// channel x, y, z, heading a `stiffness`, a `damping` and the disturbance bound
/// `disturbance_bound`, and the bound `rho` of the whole disturbance vector.
/// A channel marked `identified: false` (with a `reason`) keeps the nominal gains, with a
/// warning, and no disturbance bound (`channel_rho` < 0).
/// Other keys (standard errors, NRMSEs, feed-forward terms) are for people and are ignored here.

#include <array>
#include <string>
#include <vector>

#include "wayguide/guidance/reduced_model.hpp"

namespace wayguide::scenario {

struct IdentifiedModel {
  ReducedModelGains gains;
  double rho =
      -1.0;  ///< bound on ‖d̂‖ of the input-referred disturbance; < 0 when the file has none
  /// Each channel's bound `disturbance_bound` (x, y, z, heading: m, m, m, rad); < 0 where the
  /// file has none.
  Eigen::Vector4d channel_rho = Eigen::Vector4d::Constant(-1.0);
  std::array<bool, 4> identified{true, true, true, true};  ///< per channel
  std::vector<std::string> warnings;  ///< one per channel left at its nominal gains
};

/// Throws ConfigError naming the file, line and key. `nominal`: the gains of a channel the file
/// marks as not identified.
IdentifiedModel load_model_file(const std::string& file, const ReducedModelGains& nominal = {});

}  // namespace wayguide::scenario
