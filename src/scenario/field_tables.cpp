#include "wayguide/scenario/field_tables.hpp"

#include "wayguide/control/inner_loop.hpp"
#include "wayguide/guidance/agsmc.hpp"
#include "wayguide/guidance/reference_filter.hpp"
#include "wayguide/guidance/super_twisting.hpp"
#include "wayguide/guidance/waypoint_supervisor.hpp"
#include "wayguide/scenario/scenario.hpp"
#include "wayguide/sim/disturbances.hpp"
#include "wayguide/sim/measurement.hpp"
#include "wayguide/sim/simulator.hpp"
#include "wayguide/sim/wind.hpp"
#include "wayguide/vehicle/params.hpp"

namespace wayguide::scenario {

std::vector<std::pair<std::string, std::vector<config::FieldRow>>> scenario_field_tables() {
  using config::field_rows;
  // Sections named as the registries name their plug-ins (as mpc_field_tables does).
  const std::string agsmc = std::string("guidance.") + AgsmcGuidance::kName + ".";
  const std::string super_twisting = std::string("guidance.") + SuperTwistingGuidance::kName + ".";
  const std::string sinusoid = SinusoidalDisturbance::kName;
  const std::string dryden = DrydenWind::kName;
  const SinusoidalDisturbance paper = SinusoidalDisturbance::paper();
  // A struct joins here once it has visit_fields and its section is read through them.
  return {
      {"divergence", field_rows<DivergenceParams>("divergence.")},
      {"vehicle", field_rows<VehicleParams>("vehicle.")},
      {"inner_loop", field_rows<InnerLoopGains>("inner_loop.")},
      {"reference", field_rows<ReferenceFilterParams>("reference.")},
      {"waypoints", field_rows<SupervisorParams>("waypoints.")},
      {"measurement", field_rows<MeasurementParams>("measurement.")},
      {"limits", field_rows<ScenarioLimits>("limits.")},
      {AgsmcGuidance::kName, field_rows<AgsmcParams>(agsmc)},
      {"known_bound", field_rows<KnownDisturbanceBound>(agsmc + "known_bound.")},
      {SuperTwistingGuidance::kName, field_rows<SuperTwistingParams>(super_twisting)},
      {sinusoid + ".force", field_rows<SinusoidAxes>("force.", paper.force())},
      {sinusoid + ".torque", field_rows<SinusoidAxes>("torque.", paper.torque())},
      {SumOfSines::kName, field_rows<SineComponent>("force[].")},
      {RandomWalkDisturbance::kName, field_rows<RandomWalkParams>("")},
      {dryden, field_rows<DrydenParams>("")},
      {dryden + ".drag", field_rows<DragParams>("drag.")},
  };
}

}  // namespace wayguide::scenario
