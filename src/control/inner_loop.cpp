#include "wayguide/control/inner_loop.hpp"

#include <algorithm>
#include <cmath>

namespace wayguide {

void InnerLoopGains::validate() const { validate_fields(*this, "inner_loop"); }

CascadedInnerLoop::CascadedInnerLoop(const VehicleParams& vehicle, const InnerLoopGains& gains)
    : vehicle_((vehicle.validate(), vehicle)),
      gains_((gains.validate(), gains)),
      mixer_(vehicle_) {}

InnerLoopOutput CascadedInnerLoop::compute(const PlantState& s, const GuidanceCommand& cmd) const {
  InnerLoopOutput out;
  const double m = vehicle_.mass;
  // eq. (5): f̄ = −m (K3 (r − r̄) + K4 ṙ − g e3)
  out.force_command_g = -m * (gains_.K3.cwiseProduct(s.r_g - cmd.position_g) +
                              gains_.K4.cwiseProduct(s.v_g) - Vector3(0.0, 0.0, vehicle_.gravity));
  const double f_norm = out.force_command_g.norm();
  // A vanishing force command has no direction: keep the vehicle level.
  const Vector3 z_bar = f_norm > 1e-9 ? Vector3(out.force_command_g / f_norm) : Vector3::UnitZ();
  out.thrust = gains_.thrust_mode == ThrustMode::Norm
                   ? f_norm
                   : std::max(0.0, out.force_command_g.dot(s.D_bg.row(2).transpose()));

  // Desired attitude D̄ = R3(ψ̄) R2(ᾱ2) R1(ᾱ1) with ᾱ2 = asin(z̄1), ᾱ1 = atan2(−z̄2, z̄3). The
  // rows of R2 R1 follow from z̄ without trigonometry: row 3 is z̄ itself, and with
  // c2 = ‖(z̄2, z̄3)‖, s1 = −z̄2/c2, c1 = z̄3/c2 the others are (c2, s2 s1, −s2 c1), (0, c1, s1).
  // z̄ is a unit vector: a plain square root cannot overflow here, and costs less than hypot.
  const double c2 = std::sqrt(z_bar.y() * z_bar.y() + z_bar.z() * z_bar.z());
  const double s2 = z_bar.x();
  const double s1 = c2 > 0.0 ? -z_bar.y() / c2 : 0.0;
  const double c1 = c2 > 0.0 ? z_bar.z() / c2 : 1.0;
  Matrix3 tilt;
  tilt << c2, s2 * s1, -s2 * c1,  //
      0.0, c1, s1,                //
      z_bar.x(), z_bar.y(), z_bar.z();
  const Matrix3 D_desired = frame_rotation3(cmd.heading) * tilt;

  // eq. (4): τ̄ = −J (K1 α̃ + K2 ω + J⁻¹ [(Jω)×] ω), α̃ the 1-2-3 angles of D̃ = D D̄ᵀ
  const Vector3 angle_error = angles123_from_dcm(s.D_bg * D_desired.transpose());
  const Vector3& J = vehicle_.inertia_diagonal;
  const Vector3 Jw = J.cwiseProduct(s.w_b);
  out.torque_command_b =
      -(J.cwiseProduct(gains_.K1.cwiseProduct(angle_error) + gains_.K2.cwiseProduct(s.w_b)) +
        Jw.cross(s.w_b));
  out.rotors = mixer_.mix(out.thrust, out.torque_command_b);
  return out;
}

HeadingMeasurement measure_heading(const PlantState& s) {
  // α3 = atan2(−D21, D11) and, from the 1-2-3 kinematics, ψ̇ = ω3 − s2 (c3 ω1 − s3 ω2)/c2 with
  // c2 c3 = D11, −c2 s3 = D21, s2 = D31: no further trigonometry needed.
  const Matrix3& D = s.D_bg;
  const double c2_sq = D(0, 0) * D(0, 0) + D(1, 0) * D(1, 0);
  const double rate = s.w_b.z() - D(2, 0) * (D(0, 0) * s.w_b.x() + D(1, 0) * s.w_b.y()) / c2_sq;
  return {std::atan2(-D(1, 0), D(0, 0)), rate};
}

}  // namespace wayguide
