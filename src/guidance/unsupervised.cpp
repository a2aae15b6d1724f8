#include "wayguide/guidance/agsmc.hpp"

namespace wayguide {

GuidanceCommand UnsupervisedGuidance::update(const GuidanceInput& input) {
  GuidanceCommand cmd;
  cmd.position_g = input.reference.eta.head<3>();
  cmd.heading = input.reference.eta[kChannelHeading];
  return cmd;
}

}  // namespace wayguide
