#include "wayguide/vehicle/plant.hpp"

#include <algorithm>
#include <cmath>

namespace wayguide {
namespace {

PlantState advance(const PlantState& s, const PlantDerivative& d, double h) {
  PlantState out;
  out.r_g = s.r_g + h * d.r_g;
  out.v_g = s.v_g + h * d.v_g;
  out.D_bg = s.D_bg + h * d.D_bg;
  out.w_b = s.w_b + h * d.w_b;
  for (std::size_t i = 0; i < kRotorCount; ++i)
    out.rotor_speed[i] = s.rotor_speed[i] + h * d.rotor_speed[i];
  return out;
}

}  // namespace

PlantDerivative plant_derivative(const VehicleParams& params, const Mixer& mixer,
                                 const PlantState& state, const RotorCommand& command,
                                 const Wrench& disturbance) {
  const Eigen::Vector4d produced = mixer.wrench_from_speeds(state.rotor_speed);
  const Vector3& J = params.inertia_diagonal;
  const Vector3 Jw = J.cwiseProduct(state.w_b);
  const Vector3 torque = produced.tail<3>() + disturbance.torque_b;

  PlantDerivative d;
  d.r_g = state.v_g;
  // The thrust acts along the body z axis, whose ground coordinates are the third row of D.
  const Vector3 thrust_g = produced[0] * state.D_bg.row(2).transpose();
  d.v_g = (thrust_g + disturbance.force_g) / params.mass - Vector3(0.0, 0.0, params.gravity);
  d.D_bg = -skew(state.w_b) * state.D_bg;
  d.w_b = (Jw.cross(state.w_b) + torque).cwiseQuotient(J);
  const double inv_tau = 1.0 / params.rotor.time_constant;
  for (std::size_t i = 0; i < kRotorCount; ++i)
    d.rotor_speed[i] = (command.speed[i] - state.rotor_speed[i]) * inv_tau;
  return d;
}

MultirotorPlant::MultirotorPlant(const VehicleParams& params)
    : params_((params.validate(), params)), mixer_(params_) {}

void MultirotorPlant::step(double t, double dt, const RotorCommand& command,
                           const Disturbance& disturbance, PlantState& state) const {
  const double half = 0.5 * dt;
  const PlantDerivative k1 =
      plant_derivative(params_, mixer_, state, command, disturbance.wrench(t, state));
  const PlantState s2 = advance(state, k1, half);
  const PlantDerivative k2 =
      plant_derivative(params_, mixer_, s2, command, disturbance.wrench(t + half, s2));
  const PlantState s3 = advance(state, k2, half);
  const PlantDerivative k3 =
      plant_derivative(params_, mixer_, s3, command, disturbance.wrench(t + half, s3));
  const PlantState s4 = advance(state, k3, dt);
  const PlantDerivative k4 =
      plant_derivative(params_, mixer_, s4, command, disturbance.wrench(t + dt, s4));

  const double w = dt / 6.0;
  state.r_g += w * (k1.r_g + 2.0 * k2.r_g + 2.0 * k3.r_g + k4.r_g);
  state.v_g += w * (k1.v_g + 2.0 * k2.v_g + 2.0 * k3.v_g + k4.v_g);
  state.D_bg += w * (k1.D_bg + 2.0 * k2.D_bg + 2.0 * k3.D_bg + k4.D_bg);
  state.D_bg = reorthonormalize(state.D_bg);
  state.w_b += w * (k1.w_b + 2.0 * k2.w_b + 2.0 * k3.w_b + k4.w_b);
  for (std::size_t i = 0; i < kRotorCount; ++i) {
    const double ds =
        k1.rotor_speed[i] + 2.0 * k2.rotor_speed[i] + 2.0 * k3.rotor_speed[i] + k4.rotor_speed[i];
    state.rotor_speed[i] =
        std::clamp(state.rotor_speed[i] + w * ds, params_.rotor.min_speed, params_.rotor.max_speed);
  }
}

PlantState MultirotorPlant::hover_state(const Vector3& r_g, double heading) const {
  PlantState s;
  s.r_g = r_g;
  s.D_bg = frame_rotation3(heading);
  s.rotor_speed.fill(params_.hover_rotor_speed());
  return s;
}

}  // namespace wayguide

namespace wayguide {

bool PlantState::all_finite() const {
  bool ok = r_g.allFinite() && v_g.allFinite() && D_bg.allFinite() && w_b.allFinite();
  for (double w : rotor_speed) ok = ok && std::isfinite(w);
  return ok;
}

}  // namespace wayguide
