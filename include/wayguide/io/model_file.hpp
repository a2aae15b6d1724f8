#pragma once
/// @file
/// The model file `wayguide identify` writes (model.yaml) as the guidance reads it back: per
/// channel x, y, z, heading a `stiffness`, a `damping` and the disturbance bound
/// `disturbance_bound`, and the bound `rho` of the whole disturbance vector.
/// Other keys (standard errors, NRMSEs, feed-forward terms) are for people and are ignored here.

#include <string>

#include "wayguide/guidance/reduced_model.hpp"

namespace wayguide::io {

struct IdentifiedModel {
  ReducedModelGains gains;
  double rho =
      -1.0;  ///< bound on ‖d̂‖ of the input-referred disturbance; < 0 when the file has none
  /// Each channel's bound `disturbance_bound` (x, y, z, heading: m, m, m, rad); < 0 where the
  /// file has none.
  Eigen::Vector4d channel_rho = Eigen::Vector4d::Constant(-1.0);
};

/// Throws ConfigError naming the file, line and key.
IdentifiedModel load_model_file(const std::string& file);

}  // namespace wayguide::io
