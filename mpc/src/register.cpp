#include "wayguide/mpc/register.hpp"

#include <stdexcept>

#include "wayguide/mpc/mpc_guidance.hpp"

namespace wayguide::mpc {
namespace {

int read_int(config::YamlMap& m, const std::string& key, int fallback, int max) {
  const std::uint64_t v = m.unsigned_integer(key, static_cast<std::uint64_t>(fallback));
  if (v > static_cast<std::uint64_t>(max)) m.fail(key, "must be <= " + std::to_string(max));
  return static_cast<int>(v);
}

}  // namespace

MpcParams read_mpc_params(config::YamlMap& map, const scenario::GuidanceContext& context,
                          bool disturbance_observer) {
  MpcParams p = disturbance_observer ? MpcParams::offset_free() : MpcParams{};
  // Thrust defaults scale with the vehicle: keep a fifth of hover as the least vertical thrust
  // and a fifth of the rotors' total in reserve for the attitude loop (mpc_field_tables() gives
  // them to docs/mpc.md).
  const double hover = context.vehicle_mass * context.gravity;
  p.constraints.min_thrust = 0.2 * hover;
  p.constraints.max_thrust =
      context.max_total_thrust > 0.0 ? 0.8 * context.max_total_thrust : 2.5 * hover;

  p.horizon = read_int(map, "horizon", p.horizon, 500);
  config::read_fields(map, p);  // step, attitude_lag, attitude_time_constant

  config::YamlMap w = map.map("weights");
  config::read_fields(w, p.weights);  // its field list: every key, rule and default
  w.finish();

  config::YamlMap c = map.map("constraints");
  config::read_fields(c, p.constraints);  // its field list, over the thrust defaults above
  if (context.max_total_thrust > 0.0 && p.constraints.max_thrust > context.max_total_thrust)
    c.fail("max_thrust",
           "exceeds the rotors' total thrust " + std::to_string(context.max_total_thrust) + " N");
  c.finish();

  config::YamlMap s = map.map("solver");
  MpcSolverOptions& o = p.solver;
  o.max_iterations = read_int(s, "max_iterations", o.max_iterations, 100000);
  o.max_cpu_time = s.positive("max_cpu_time", o.max_cpu_time);
  o.tolerance = s.positive("tolerance", o.tolerance);
  o.acceptable_tolerance = s.positive("acceptable_tolerance", o.acceptable_tolerance);
  o.acceptable_iterations = read_int(s, "acceptable_iterations", o.acceptable_iterations, 1000);
  o.warm_start = s.boolean("warm_start", o.warm_start);
  o.mu_init = s.positive("mu_init", o.mu_init);
  o.warm_start_push = s.positive("warm_start_push", o.warm_start_push);
  o.mu_strategy = s.choice("mu_strategy", o.mu_strategy, {"monotone", "adaptive"});
  o.print_level = read_int(s, "print_level", o.print_level, 12);
  o.max_consecutive_failures =
      read_int(s, "max_consecutive_failures", o.max_consecutive_failures, 100000);
  o.max_retry_interval = read_int(s, "max_retry_interval", o.max_retry_interval, 100000);
  if (o.max_retry_interval < 1) s.fail("max_retry_interval", "must be >= 1");
  s.finish();

  if (disturbance_observer) {
    config::YamlMap b = map.map("observer");
    config::read_fields(b, p.observer);  // its field list: every key, rule and default
    b.finish();
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    map.fail_here(e.what());
  }
  return p;
}

std::vector<std::pair<std::string, std::vector<config::FieldRow>>> mpc_field_tables() {
  using config::field_rows;
  const std::string mpc = MpcGuidance::kName;
  const std::string mpc_do = MpcGuidance::kOffsetFreeName;
  const std::string prefix = "guidance." + mpc + ".constraints.";
  std::vector<config::FieldRow> constraints = field_rows<MpcConstraints>(prefix);
  // The thrust bounds' defaults are read_mpc_params's, from the vehicle, not the struct's.
  for (config::FieldRow& row : constraints) {
    if (row.key == prefix + "min_thrust") row.default_value = "0.2 m g";
    if (row.key == prefix + "max_thrust") row.default_value = "0.8 × 4 k_f ω_max²";
  }
  return {
      {mpc, field_rows<MpcParams>("guidance." + mpc + ".")},
      {mpc + ".weights", field_rows<MpcWeights>("guidance." + mpc + ".weights.")},
      {mpc + ".constraints", constraints},
      {mpc_do + ".observer", field_rows<ObserverParams>("guidance." + mpc_do + ".observer.")},
  };
}

namespace {

// Debian's MUMPS is not thread-safe: every Ipopt call holds one process-wide lock, so the laws
// are marked process-serialized (campaigns then fly them in worker processes).
scenario::GuidanceLaw mpc_law(const char* name, const char* description, bool observer) {
  scenario::GuidanceBuilder build =
      [observer, name](config::YamlMap& map,
                       const scenario::GuidanceContext& ctx) -> std::unique_ptr<Guidance> {
    const MpcParams params = read_mpc_params(map, ctx, observer);
    MpcVehicle vehicle;
    vehicle.mass = ctx.vehicle_mass;
    vehicle.gravity = ctx.gravity;
    vehicle.guidance_step = ctx.step;
    try {
      return std::make_unique<MpcGuidance>(params, ctx.model, vehicle, ctx.environment, name);
    } catch (const std::invalid_argument& e) {
      map.fail_here(e.what());
    }
  };
  return {name, description, std::move(build), true};
}

}  // namespace
}  // namespace wayguide::mpc

// The list of the lines below (generated; cmake/plugins.cmake).
void wayguide_mpc_guidance_laws(wayguide::scenario::GuidanceRegistry& registry);

void wayguide::mpc::register_mpc_guidance(scenario::GuidanceRegistry& registry) {
  wayguide_mpc_guidance_laws(registry);
}

using wayguide::mpc::mpc_law;

WAYGUIDE_GUIDANCE_LAW(mpc, mpc_law(wayguide::mpc::MpcGuidance::kName,
                                   "model predictive guidance on the reduced model, solved with "
                                   "Ipopt (docs/mpc.md)",
                                   false));
WAYGUIDE_GUIDANCE_LAW(mpc_do, mpc_law(wayguide::mpc::MpcGuidance::kOffsetFreeName,
                                      "offset-free MPC: the mpc with an input-disturbance Kalman "
                                      "filter (docs/mpc.md)",
                                      true));
