// Anchor: MuJoCo's RK4 step of the same vehicle: a free body with the quadrotor's mass and
// inertia, four rotor thrusts as actuators on sites at the rotor positions (thrust along z_b and
// the reaction torque), integrator RK4, the same step; the same PD loop as the Eigen anchor.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include "anchor_vehicle.hpp"

namespace {

using wayguide::bench::anchor_target;
using wayguide::bench::AnchorController;

std::string quadrotor_xml(const wayguide::VehicleParams& v, double dt) {
  constexpr double kPi = 3.14159265358979323846;
  const double a = v.half_frontal_angle;
  const double angle[4] = {a, kPi - a, kPi + a, -a};
  const double spin[4] = {1.0, -1.0, 1.0, -1.0};
  const double yaw_ratio = v.rotor.drag_coefficient / v.rotor.thrust_coefficient;
  std::ostringstream x;
  x.precision(17);
  x << "<mujoco><option timestep=\"" << dt << "\" integrator=\"RK4\" gravity=\"0 0 " << -v.gravity
    << "\"/><worldbody><body name=\"quad\" pos=\"0 0 0\"><freejoint/>"
    << "<inertial pos=\"0 0 0\" mass=\"" << v.mass << "\" diaginertia=\"" << v.inertia_diagonal.x()
    << ' ' << v.inertia_diagonal.y() << ' ' << v.inertia_diagonal.z() << "\"/>";
  for (int i = 0; i < 4; ++i)
    x << "<site name=\"rotor" << i << "\" pos=\"" << v.arm_length * std::cos(angle[i]) << ' '
      << v.arm_length * std::sin(angle[i]) << " 0\"/>";
  x << "</body></worldbody><actuator>";
  for (int i = 0; i < 4; ++i)
    x << "<motor site=\"rotor" << i << "\" gear=\"0 0 1 0 0 " << spin[i] * yaw_ratio << "\"/>";
  x << "</actuator></mujoco>";
  return x.str();
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

std::unique_ptr<mjModel, ModelDeleter> load(const std::string& xml, std::string& error) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "quadrotor.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    error = "cannot make the in-memory model file";
    return nullptr;
  }
  const int i = mj_findFileVFS(vfs.get(), name);
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[i]));
  char message[1000] = "";
  std::unique_ptr<mjModel, ModelDeleter> m(mj_loadXML(name, vfs.get(), message, sizeof message));
  mj_deleteVFS(vfs.get());
  if (!m) error = message;
  return m;
}

void BM_AnchorMujocoRk4Step(benchmark::State& state) {
  const wayguide::VehicleParams vehicle;
  const AnchorController ctrl{vehicle};
  std::string error;
  const auto model = load(quadrotor_xml(vehicle, 0.01), error);
  if (!model) {
    state.SkipWithError(("MuJoCo could not load the quadrotor: " + error).c_str());
    return;
  }
  const std::unique_ptr<mjData, DataDeleter> data(mj_makeData(model.get()));
  mjData* d = data.get();
  long k = 0;
  for (auto _ : state) {
    // qpos = (x, y, z, quaternion w x y z), qvel = (v ground, ω body).
    const Eigen::Map<const Eigen::Vector3d> r(d->qpos), vel(d->qvel), w(d->qvel + 3);
    const Eigen::Matrix3d R =
        Eigen::Quaterniond(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6]).toRotationMatrix();
    const Eigen::Vector4d f = ctrl.thrusts(r, vel, R, w, anchor_target(k));
    for (int i = 0; i < 4; ++i) d->ctrl[i] = f[i];
    mj_step(model.get(), d);
    benchmark::DoNotOptimize(d->qpos[0]);
    if (++k == 4000) {  // restart the flight, as the closed-loop benchmark does
      k = 0;
      mj_resetData(model.get(), d);
    }
  }
  if (!std::isfinite(d->qpos[0])) state.SkipWithError("the MuJoCo anchor diverged");
}
BENCHMARK(BM_AnchorMujocoRk4Step);

}  // namespace
