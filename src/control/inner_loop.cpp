#include "wayguide/control/inner_loop.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace wayguide {
namespace {

void require_positive_gain(const char* name, const Vector3& k) {
  for (int i = 0; i < 3; ++i) {
    if (!(std::isfinite(k[i]) && k[i] > 0.0)) {
      std::ostringstream msg;
      msg << "inner_loop." << name << "(" << i + 1 << "," << i + 1 << ") must be > 0, got " << k[i];
      throw std::invalid_argument(msg.str());
    }
  }
}

}  // namespace

void InnerLoopGains::validate() const {
  require_positive_gain("K1", K1);
  require_positive_gain("K2", K2);
  require_positive_gain("K3", K3);
  require_positive_gain("K4", K4);
}

CascadedInnerLoop::CascadedInnerLoop(const VehicleParams& vehicle, const InnerLoopGains& gains)
    : vehicle_((vehicle.validate(), vehicle)), gains_((gains.validate(), gains)), mixer_(vehicle_) {}

InnerLoopOutput CascadedInnerLoop::compute(const PlantState& s, const GuidanceCommand& cmd) const {
  InnerLoopOutput out;
  const double m = vehicle_.mass;
  // eq. (5): f̄ = −m (K3 (r − r̄) + K4 ṙ − g e3)
  out.force_command_g = -m * (gains_.K3.cwiseProduct(s.r_g - cmd.position_g) +
                              gains_.K4.cwiseProduct(s.v_g) - Vector3(0.0, 0.0, vehicle_.gravity));
  const double f_norm = out.force_command_g.norm();
  // A non-positive or vanishing force command has no direction: keep the vehicle level.
  const Vector3 z_bar = f_norm > 1e-9 ? Vector3(out.force_command_g / f_norm) : Vector3::UnitZ();
  out.desired_angles = Vector3(std::atan2(-z_bar.y(), z_bar.z()),
                               std::asin(std::clamp(z_bar.x(), -1.0, 1.0)), cmd.heading);
  out.thrust = gains_.thrust_mode == ThrustMode::Norm
                   ? f_norm
                   : std::max(0.0, out.force_command_g.dot(s.D_bg.row(2).transpose()));

  // eq. (4): τ̄ = −J (K1 α̃ + K2 ω + J⁻¹ [(Jω)×] ω), α̃ the 1-2-3 angles of D̃ = D D̄ᵀ
  const Matrix3 D_desired = dcm_from_angles123(out.desired_angles);
  const Vector3 angle_error = angles123_from_dcm(s.D_bg * D_desired.transpose());
  const Vector3& J = vehicle_.inertia_diagonal;
  const Vector3 Jw = J.cwiseProduct(s.w_b);
  out.torque_command_b = -(J.cwiseProduct(gains_.K1.cwiseProduct(angle_error) +
                                          gains_.K2.cwiseProduct(s.w_b)) +
                           Jw.cross(s.w_b));
  out.rotors = mixer_.mix(out.thrust, out.torque_command_b);
  return out;
}

HeadingMeasurement measure_heading(const PlantState& s) {
  const Vector3 alpha = angles123_from_dcm(s.D_bg);
  return {alpha.z(), angle123_rates(alpha, s.w_b).z()};
}

}  // namespace wayguide
