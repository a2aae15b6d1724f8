#include "wayguide/guidance/tracking_errors.hpp"

#include "wayguide/math/rotation.hpp"

namespace wayguide {

TrackingErrors tracking_errors(const GuidanceInput& in) {
  const ReferenceSample& ref = in.reference;
  TrackingErrors e;
  e.position << in.r_g - ref.eta.head<3>(), wrap_angle(in.heading - ref.eta[kChannelHeading]);
  e.rate << in.v_g - ref.eta_dot.head<3>(), in.heading_rate - ref.eta_dot[kChannelHeading];
  return e;
}

}  // namespace wayguide
