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

Eigen::Vector4d reduced_drift(const TrackingErrors& e, const ReferenceSample& ref,
                              const ReducedModelGains& model) {
  const Eigen::Vector4d& k = model.stiffness;
  const Eigen::Vector4d& c = model.damping;
  return -k.cwiseProduct(e.position) - c.cwiseProduct(e.rate) - k.cwiseProduct(ref.eta) -
         c.cwiseProduct(ref.eta_dot) - ref.eta_ddot;
}

}  // namespace wayguide
