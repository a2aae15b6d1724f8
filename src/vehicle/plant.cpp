#include "wayguide/vehicle/plant.hpp"

#include <algorithm>
#include <cmath>

#include "wayguide/math/rk4.hpp"

namespace wayguide {
namespace {

// The RK4 stages below call this four times a step: inlined (with the mixer's wrench and the skew
// product written here rather than called across translation units) it keeps every intermediate
// in registers. The expressions are plant_derivative's, term for term, so the results are the
// same bit for bit.
[[gnu::always_inline]] inline PlantDerivative derivative(const VehicleParams& params,
                                                         const Eigen::Matrix4d& allocation,
                                                         const PlantState& state,
                                                         const RotorCommand& command,
                                                         const Wrench& disturbance) {
  Eigen::Vector4d thrusts;
  for (int i = 0; i < kRotorCount; ++i) {
    const double w = state.rotor_speed[static_cast<std::size_t>(i)];
    thrusts[i] = params.rotor.thrust_coefficient * w * w;
  }
  const Eigen::Vector4d produced = allocation * thrusts;
  const Vector3& J = params.inertia_diagonal;
  const Vector3 Jw = J.cwiseProduct(state.w_b);
  const Vector3 torque = produced.tail<3>() + disturbance.torque_b;

  PlantDerivative d;
  d.r_g = state.v_g;
  // The thrust acts along the body z axis, whose ground coordinates are the third row of D.
  const Vector3 thrust_g = produced[0] * state.D_bg.row(2).transpose();
  d.v_g = (thrust_g + disturbance.force_g) / params.mass - Vector3(0.0, 0.0, params.gravity);
  // Ḋ = −[ω×] D, column by column: −ω × c = c × ω. The same products and sums as the 3×3
  // product with its zeros, without the multiplications by zero (bit for bit the same).
  for (int j = 0; j < 3; ++j) d.D_bg.col(j) = state.D_bg.col(j).cross(state.w_b);
  d.w_b = (Jw.cross(state.w_b) + torque).cwiseQuotient(J);
  const double inv_tau = 1.0 / params.rotor.time_constant;
  for (std::size_t i = 0; i < kRotorCount; ++i)
    d.rotor_speed[i] = (command.speed[i] - state.rotor_speed[i]) * inv_tau;
  return d;
}

[[gnu::always_inline]] inline PlantState advance(const PlantState& s, const PlantDerivative& d,
                                                 double h) {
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
  return derivative(params, mixer.allocation(), state, command, disturbance);
}

MultirotorPlant::MultirotorPlant(const VehicleParams& params)
    : params_((params.validate(), params)), mixer_(params_) {}

// Flattened: the RK4 template, its stages and the derivative inline into one body.
[[gnu::flatten]] void MultirotorPlant::step(double t, double dt, const RotorCommand& command,
                                            const Disturbance& disturbance,
                                            PlantState& state) const {
  const Eigen::Matrix4d& A = mixer_.allocation();
  disturbance.begin_step(t, dt);
  const double half = 0.5 * dt;
  const double stage_offset[4] = {0.0, half, half, dt};
  const auto f = [&](int stage, const PlantState& s) {
    return derivative(params_, A, s, command, disturbance.wrench(t + stage_offset[stage], s));
  };
  const auto weighted_sum = [](const PlantDerivative& k1, const PlantDerivative& k2,
                               const PlantDerivative& k3, const PlantDerivative& k4) {
    PlantDerivative d;
    d.r_g = k1.r_g + 2.0 * k2.r_g + 2.0 * k3.r_g + k4.r_g;
    d.v_g = k1.v_g + 2.0 * k2.v_g + 2.0 * k3.v_g + k4.v_g;
    d.D_bg = k1.D_bg + 2.0 * k2.D_bg + 2.0 * k3.D_bg + k4.D_bg;
    d.w_b = k1.w_b + 2.0 * k2.w_b + 2.0 * k3.w_b + k4.w_b;
    for (std::size_t i = 0; i < kRotorCount; ++i)
      d.rotor_speed[i] =
          k1.rotor_speed[i] + 2.0 * k2.rotor_speed[i] + 2.0 * k3.rotor_speed[i] + k4.rotor_speed[i];
    return d;
  };
  state = rk4_step(state, dt, f, advance, weighted_sum);
  state.D_bg = reorthonormalize(state.D_bg);
  for (double& w : state.rotor_speed)
    w = std::clamp(w, params_.rotor.min_speed, params_.rotor.max_speed);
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
