#pragma once
/// @file
/// The model file `wayguide identify` writes (model.yaml) as the guidance reads it back: per
/// channel x, y, z, heading a `stiffness` and a `damping`, and the disturbance bound `rho`.
/// Other keys (standard errors, NRMSEs, feed-forward terms) are for people and are ignored here.

#include <string>

#include "wayguide/guidance/reduced_model.hpp"

namespace wayguide::io {

struct IdentifiedModel {
  ReducedModelGains gains;
  double rho = -1.0;  ///< max ‖d̂‖ of the input-referred disturbance; < 0 when the file has none
};

/// Throws ConfigError naming the file, line and key.
IdentifiedModel load_model_file(const std::string& file);

}  // namespace wayguide::io
