// Anchor: a minimal hand-written Eigen plant (rigid body, RK4, no rotor lag) with a PD loop, on
// the same vehicle and step as wayguide's closed loop.
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include "anchor_vehicle.hpp"

namespace {

using wayguide::bench::anchor_target;
using wayguide::bench::AnchorController;

struct RigidBody {
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // body → ground
  Eigen::Vector3d w = Eigen::Vector3d::Zero();      // body rates
};

Eigen::Matrix3d hat(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

RigidBody derivative(const RigidBody& s, const Eigen::Vector4d& wrench, double mass,
                     const Eigen::Vector3d& J, double g) {
  RigidBody d;
  d.r = s.v;
  d.v = wrench[0] / mass * s.R.col(2) - Eigen::Vector3d(0.0, 0.0, g);
  d.R = s.R * hat(s.w);
  d.w = (wrench.tail<3>() - s.w.cross(J.cwiseProduct(s.w))).cwiseQuotient(J);
  return d;
}

RigidBody add(const RigidBody& s, const RigidBody& d, double h) {
  return {s.r + h * d.r, s.v + h * d.v, s.R + h * d.R, s.w + h * d.w};
}

void BM_AnchorEigenPdStep(benchmark::State& state) {
  const AnchorController ctrl{wayguide::VehicleParams{}};
  const auto& veh = ctrl.vehicle();
  const double dt = 0.01;
  RigidBody s;
  long k = 0;
  for (auto _ : state) {
    const Eigen::Vector4d wrench = ctrl.wrench(ctrl.thrusts(s.r, s.v, s.R, s.w, anchor_target(k)));
    const RigidBody k1 = derivative(s, wrench, veh.mass, veh.inertia_diagonal, veh.gravity);
    const RigidBody k2 =
        derivative(add(s, k1, 0.5 * dt), wrench, veh.mass, veh.inertia_diagonal, veh.gravity);
    const RigidBody k3 =
        derivative(add(s, k2, 0.5 * dt), wrench, veh.mass, veh.inertia_diagonal, veh.gravity);
    const RigidBody k4 =
        derivative(add(s, k3, dt), wrench, veh.mass, veh.inertia_diagonal, veh.gravity);
    s.r += dt / 6.0 * (k1.r + 2.0 * k2.r + 2.0 * k3.r + k4.r);
    s.v += dt / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
    s.R += dt / 6.0 * (k1.R + 2.0 * k2.R + 2.0 * k3.R + k4.R);
    s.w += dt / 6.0 * (k1.w + 2.0 * k2.w + 2.0 * k3.w + k4.w);
    benchmark::DoNotOptimize(s);
    if (++k == 4000) {  // restart the flight, as the closed-loop benchmark does
      k = 0;
      s = RigidBody{};
    }
  }
  if (!s.r.allFinite()) state.SkipWithError("the Eigen anchor diverged");
}
BENCHMARK(BM_AnchorEigenPdStep);

}  // namespace
