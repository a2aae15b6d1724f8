#pragma once
// The reduced closed-loop model (6)–(7) as a plant for testing guidance laws on the model they
// are designed on: per channel q̈ = −k q − c q̇ + k (u + d), RK4 with u held over the step and
// d evaluated at the stage times.

#include <functional>

#include "wayguide/guidance/guidance.hpp"
#include "wayguide/guidance/reduced_model.hpp"
#include "wayguide/math/rotation.hpp"

namespace wayguide::testing {

struct ReducedState {
  Eigen::Vector4d q = Eigen::Vector4d::Zero();  // x, y, z, ψ
  Eigen::Vector4d q_dot = Eigen::Vector4d::Zero();
};

inline ReducedState reduced_step(const ReducedModelGains& g, const ReducedState& s,
                                 const Eigen::Vector4d& u,
                                 const std::function<Eigen::Vector4d(double)>& d, double t,
                                 double h) {
  auto f = [&](const ReducedState& x, double tt, ReducedState& dx) {
    const Eigen::Vector4d in = u + d(tt);
    dx.q = x.q_dot;
    for (int i = 0; i < 4; ++i)
      dx.q_dot[i] =
          reduced_channel_acceleration(g.stiffness[i], g.damping[i], x.q[i], x.q_dot[i], in[i]);
  };
  ReducedState k1, k2, k3, k4, tmp;
  f(s, t, k1);
  tmp = {s.q + 0.5 * h * k1.q, s.q_dot + 0.5 * h * k1.q_dot};
  f(tmp, t + 0.5 * h, k2);
  tmp = {s.q + 0.5 * h * k2.q, s.q_dot + 0.5 * h * k2.q_dot};
  f(tmp, t + 0.5 * h, k3);
  tmp = {s.q + h * k3.q, s.q_dot + h * k3.q_dot};
  f(tmp, t + h, k4);
  ReducedState out;
  out.q = s.q + h / 6.0 * (k1.q + 2 * k2.q + 2 * k3.q + k4.q);
  out.q_dot = s.q_dot + h / 6.0 * (k1.q_dot + 2 * k2.q_dot + 2 * k3.q_dot + k4.q_dot);
  return out;
}

inline GuidanceInput reduced_input(double t, const ReducedState& s, const ReferenceSample& ref) {
  GuidanceInput in;
  in.t = t;
  in.r_g = s.q.head<3>();
  in.v_g = s.q_dot.head<3>();
  in.heading = wrap_angle(s.q[3]);
  in.heading_rate = s.q_dot[3];
  in.reference = ref;
  return in;
}

}  // namespace wayguide::testing
